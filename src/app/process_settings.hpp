#pragma once

namespace micpdem {

// Process-wide settings that only the program (app/) makes, for the unit cell's finite elements:
// `threads` OpenMP threads with one active parallel level (each load case on one thread, so the
// bits do not depend on the count), one BLAS thread (CHOLMOD's supernodal factorisation calls the
// system BLAS, whose own spinning threads compete with the load cases'), and, for the implicit
// gradient model's LU factors, glibc keeping freed memory for reuse. Call it before any thread
// starts or allocates.
void prepare_process_for_unit_cell(int threads, bool implicit_gradient);

}  // namespace micpdem
