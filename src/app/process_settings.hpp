#pragma once

namespace micpdem {

// Process-wide settings that only the program (app/) makes, for the unit cell's finite elements:
// `threads` OpenMP threads with one active parallel level (each load case on one thread, so the
// bits do not depend on the count), one BLAS thread (CHOLMOD's supernodal factorisation calls the
// system BLAS, whose own spinning threads compete with the load cases'), and, for the implicit
// gradient model's LU factors, glibc keeping freed memory for reuse. Call it before any thread
// starts or allocates.
void prepare_process_for_unit_cell(int threads, bool implicit_gradient);

// libgomp reads its wait policy from the environment once, when it is loaded, before main().
// Its default lets a thread that reaches a barrier spin for a long time; when another process
// holds the other core, the spinning thread takes the time the thread it waits for needs, and a
// 2-thread run becomes several times slower than a 1-thread one. Called first in main(): when the
// user has set neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT, sets a short spin (waiting threads
// sleep after a few microseconds) and re-executes the program with the same arguments, so the
// policy is in place before libgomp starts. Returns only when no re-execution was needed or it
// failed (then the run goes on with libgomp's default).
void use_short_openmp_spin(char** argv);

}  // namespace micpdem
