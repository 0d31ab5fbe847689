#include "unitcell/calculix.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/process.hpp"

namespace micpdem::unitcell {

void write_calculix_deck(const CalculixProblem& p, const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  std::ofstream out(folder / "job.inp");
  if (!out) throw std::runtime_error("cannot write " + (folder / "job.inp").string());
  out << "** micpdem unit cell: reference deck for CalculiX (C3D10 = Gmsh tet10, nodes 9/10 "
         "swapped)\n*NODE\n";
  const Mesh& m = *p.mesh;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    // CalculiX reads at most 20 characters per number: 14 significant digits.
    out << fmt::format("{}, {:.13e}, {:.13e}, {:.13e}\n", i + 1, m.nodes[i].x(), m.nodes[i].y(),
                       m.nodes[i].z());
  }
  // Gmsh's mid-edge nodes 8 (edge 3-2) and 9 (edge 3-1) are C3D10's 10 and 9.
  constexpr int kOrder[10] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 8};
  for (std::size_t r = 0; r < p.region_materials.size(); ++r) {
    out << fmt::format("*ELEMENT, TYPE=C3D10, ELSET=E{}\n", r);
    for (std::size_t e = 0; e < m.elements.size(); ++e) {
      if (m.region[e] != static_cast<int>(r)) continue;
      out << e + 1;
      for (int a : kOrder) out << ", " << m.elements[e][a] + 1;
      out << "\n";
    }
  }
  out << "*NSET, NSET=NOUT\n";
  for (std::size_t i = 0; i < p.output_nodes.size(); ++i) {
    out << p.output_nodes[i] + 1 << ((i % 8 == 7 || i + 1 == p.output_nodes.size()) ? "\n" : ", ");
  }
  for (std::size_t r = 0; r < p.region_materials.size(); ++r) {
    const MaterialParameters& mat = p.region_materials[r];
    out << fmt::format("*MATERIAL, NAME=M{}\n*ELASTIC\n{:.13e}, {:.13e}\n", r, mat.young_modulus,
                       mat.poisson_ratio);
    if (mat.model == MaterialModel::kJ2) {
      out << fmt::format("*PLASTIC\n{:.13e}, 0.\n", mat.compressive_yield_stress);
    } else if (mat.model != MaterialModel::kElastic) {
      throw std::invalid_argument("CalculiX reference: only elastic and J2 materials");
    }
    out << fmt::format("*SOLID SECTION, ELSET=E{}, MATERIAL=M{}\n", r, r);
  }
  const double dt = 1.0 / p.increments;
  out << fmt::format("*STEP, INC={}\n*STATIC, DIRECT\n{:.13e}, 1.0\n*BOUNDARY\n", p.increments + 10,
                     dt);
  for (const auto& c : p.constraints) {
    out << fmt::format("{}, {}, {}, {:.13e}\n", c.node + 1, c.component + 1, c.component + 1,
                       c.value);
  }
  out << "*NODE PRINT, NSET=NOUT, TOTALS=ONLY\nRF\n*END STEP\n";
}

std::optional<std::vector<Vec3>> run_calculix(const std::filesystem::path& folder) {
  const int code = wait_for(start_process({"ccx", "job"}, folder, folder / "ccx.log",
                                          {"OMP_NUM_THREADS=1", "CCX_NPROC_EQUATION_SOLVER=1"}));
  if (code != 0) return std::nullopt;
  std::ifstream in(folder / "job.dat");
  if (!in) return std::nullopt;
  std::vector<Vec3> totals;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("total force") == std::string::npos) continue;
    while (std::getline(in, line)) {
      std::istringstream values(line);
      Vec3 f;
      if (values >> f.x() >> f.y() >> f.z()) {
        totals.push_back(f);
        break;
      }
    }
  }
  if (totals.empty()) return std::nullopt;
  return totals;
}

}  // namespace micpdem::unitcell
