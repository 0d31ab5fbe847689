#include "unitcell/mesh.hpp"

#include <fmt/format.h>
#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "unitcell/element.hpp"

namespace micpdem::unitcell {

namespace {

constexpr int kGmshTet10 = 11;

// Gmsh is a process-wide singleton: initialise it once, start every mesh from an empty model,
// and fix the options that make meshing reproducible (one thread) and quiet.
void start_model(const char* name) {
  static bool initialized = false;  // Gmsh 4.8 has no isInitialized()
  if (!initialized) {
    gmsh::initialize();
    initialized = true;
  }
  gmsh::clear();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads3D", 1);
  gmsh::option::setNumber("Mesh.Algorithm3D", 1);  // Delaunay
  // Surface Delaunay (5), not the default Frontal-Delaunay (6): with 6 the node positions came out
  // different from run to run (by up to 1e-8 relative, with address-space randomisation: Gmsh
  // orders some of its containers by pointer), and so did every FE result in its last digits.
  // Measured: 5 gives the same bits in every run at all levels; so does MeshAdapt (1).
  gmsh::option::setNumber("Mesh.Algorithm", 5);
  gmsh::option::setNumber("Mesh.RandomSeed", 1);
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.HighOrderOptimize", 0);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::model::add(name);
}

// Reads the tet10 elements of the given volumes (region per volume) into a Mesh, scaled by
// `scale`; nodes are numbered in the order of Gmsh's node tags (the same in every run with the
// options of start_model).
Mesh read_mesh(const std::vector<std::pair<int, int>>& volume_regions, double scale) {
  std::vector<std::size_t> tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(tags, coords, parametric, -1, -1, true, false);
  std::vector<std::size_t> order(tags.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return tags[a] < tags[b]; });
  Mesh mesh;
  std::unordered_map<std::size_t, int> index;
  for (std::size_t k : order) {
    if (index.count(tags[k])) continue;
    index[tags[k]] = static_cast<int>(mesh.nodes.size());
    mesh.nodes.emplace_back(scale * coords[3 * k], scale * coords[3 * k + 1],
                            scale * coords[3 * k + 2]);
  }
  for (const auto& [volume, region] : volume_regions) {
    std::vector<std::size_t> element_tags, node_tags;
    gmsh::model::mesh::getElementsByType(kGmshTet10, element_tags, node_tags, volume);
    for (std::size_t e = 0; e < element_tags.size(); ++e) {
      Tet10 t;
      for (int a = 0; a < 10; ++a) t[a] = index.at(node_tags[10 * e + a]);
      mesh.elements.push_back(t);
      mesh.region.push_back(region);
    }
  }
  // Used nodes only (the OCC model can carry orphan points): renumber compactly.
  std::vector<int> used(mesh.nodes.size(), -1);
  std::vector<Vec3> nodes;
  for (auto& t : mesh.elements) {
    for (int& n : t) {
      if (used[n] < 0) {
        used[n] = static_cast<int>(nodes.size());
        nodes.push_back(mesh.nodes[n]);
      }
      n = used[n];
    }
  }
  mesh.nodes = std::move(nodes);
  return mesh;
}

// Second order, then the Jacobian check; curved elements that came out inverted are repaired by
// Gmsh's high-order optimisation (needed near a = R, where the bridge meets the equator). The
// elastic analogy ("HighOrderElastic") is used: the default "HighOrder" optimiser gave different
// node positions in every run (measured at a = 0.97 R), the elastic one the same bits.
Mesh finish_second_order(const std::vector<std::pair<int, int>>& volume_regions, double scale) {
  gmsh::model::mesh::setOrder(2);
  Mesh mesh = read_mesh(volume_regions, scale);
  mesh.min_jacobian_ratio = min_jacobian_ratio(mesh);
  if (mesh.min_jacobian_ratio <= 0.0) {
    gmsh::option::setNumber("Mesh.HighOrderOptimize", 2);
    // The elastic repair first (reproducible); Gmsh's optimiser only if elements stay inverted
    // (it repairs more, but its node positions vary from run to run).
    for (const char* method : {"HighOrderElastic", "HighOrder"}) {
      try {
        gmsh::model::mesh::optimize(method);
      } catch (const std::string&) {
        // "Failed to reach critical value": the mesh may still be valid; the check below decides.
      }
      mesh = read_mesh(volume_regions, scale);
      mesh.min_jacobian_ratio = min_jacobian_ratio(mesh);
      if (mesh.min_jacobian_ratio > 0.0) break;
    }
  }
  if (mesh.min_jacobian_ratio <= 0.0) {
    throw std::runtime_error(
        fmt::format("mesh has an inverted element (min det J ratio {:.3g}) even after high-order "
                    "optimisation; refine the mesh or lower max_bridge_radius_ratio",
                    mesh.min_jacobian_ratio));
  }
  return mesh;
}

}  // namespace

double min_jacobian_ratio(const Mesh& mesh) {
  double worst = std::numeric_limits<double>::infinity();
  for (const Tet10& t : mesh.elements) {
    double det[kGaussPoints], mean = 0;
    for (int q = 0; q < kGaussPoints; ++q) {
      det[q] = gauss_geometry(mesh, t, q).det_j;
      mean += det[q] / kGaussPoints;
    }
    for (double d : det) worst = std::min(worst, mean > 0 ? d / mean : -1.0);
  }
  return worst;
}

double region_volume(const Mesh& mesh, int region) {
  double v = 0;
  for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
    if (mesh.region[e] != region) continue;
    for (int q = 0; q < kGaussPoints; ++q) {
      v += kGaussWeight * gauss_geometry(mesh, mesh.elements[e], q).det_j;
    }
  }
  return v;
}

namespace {
Mesh mesh_unit_cell_gmsh(const CellGeometry& geometry, const MeshSizes& sizes);
}  // namespace

Mesh mesh_unit_cell(const CellGeometry& geometry, const MeshSizes& sizes) {
  // A curved element at the rim can come out inverted for some a/R at coarse sizes: retry with
  // the rim and neck refined (twice at most) before giving up. Gmsh throws std::string.
  MeshSizes s = sizes;
  for (int attempt = 0;; ++attempt) {
    try {
      return mesh_unit_cell_gmsh(geometry, s);
    } catch (const std::string& message) {
      if (attempt == 2) {
        throw std::runtime_error(
            fmt::format("Gmsh failed for a/R = {}: {}", geometry.bridge_radius_ratio, message));
      }
    } catch (const std::runtime_error&) {
      if (attempt == 2) throw;
    }
    s.rim_size *= 0.6;
    s.neck_factor *= 0.7;
  }
}

namespace {
Mesh mesh_unit_cell_gmsh(const CellGeometry& geometry, const MeshSizes& sizes) {
  const double zc = 1.0 + 0.5 * geometry.gap_ratio;  // in units of R
  const double a = geometry.bridge_radius_ratio;
  const double g = geometry.gap_ratio;
  if (!(a > 0.0 && a <= 1.0)) throw std::invalid_argument("bridge radius ratio must be in (0, 1]");
  start_model("unitcell");
  namespace occ = gmsh::model::occ;
  const int s1 = occ::addSphere(0, 0, -zc, 1.0);
  const int s2 = occ::addSphere(0, 0, zc, 1.0);
  const int cylinder = occ::addCylinder(0, 0, -zc, 0, 0, 2 * zc, a);
  gmsh::vectorpair bridge, fragments;
  std::vector<gmsh::vectorpair> map;
  occ::cut({{3, cylinder}}, {{3, s1}, {3, s2}}, bridge, map, -1, true, false);
  gmsh::vectorpair all = {{3, s1}, {3, s2}};
  all.insert(all.end(), bridge.begin(), bridge.end());
  occ::fragment(all, {}, fragments, map);
  occ::synchronize();

  // Classify the volumes by their centre of mass: below -R/2 grain 1, above +R/2 grain 2.
  std::vector<std::pair<int, int>> volume_regions;
  gmsh::vectorpair volumes;
  gmsh::model::getEntities(volumes, 3);
  for (const auto& [dim, tag] : volumes) {
    double x, y, z;
    occ::getCenterOfMass(dim, tag, x, y, z);
    volume_regions.emplace_back(tag, z < -0.5 ? kGrain1 : (z > 0.5 ? kGrain2 : kCement));
  }

  // Size field: ~ neck_factor x the local cement thickness g + r^2/R near the neck, refined at
  // the rim circles (r = a, |z| = z_rim), growing away from both, capped by size_max.
  const double z_rim = zc - std::sqrt(std::max(0.0, 1.0 - a * a));
  const std::string neck = fmt::format("max({}, {}*({} + x*x + y*y) + {}*abs(z))", sizes.size_min,
                                       sizes.neck_factor, g, sizes.growth);
  const std::string rim = fmt::format("{} + {}*sqrt((sqrt(x*x + y*y) - {})^2 + (abs(z) - {})^2)",
                                      sizes.rim_size, sizes.growth, a, z_rim);
  // A thin bridge (bridge_size_ratio x a below rim_size) is meshed at bridge_size_ratio x a
  // throughout its cylinder (r <= a, |z| <= z_rim), the size growing away from it: with the rim
  // size alone a bridge of 0.2 R had two elements across its rim and its bending stiffness was
  // 15 % above the finest mesh's. A wide bridge keeps the field above: refining it there too
  // changed no stiffness at 60-100 % by more than 0.7 % (docs/decisions/0004-unitcell-mesh-convergence.md).
  const double bridge_size = sizes.bridge_size_ratio * a;
  const std::string bridge_cap =
      bridge_size > 0.0 && bridge_size < sizes.rim_size
          ? fmt::format("{} + {}*(max(0, sqrt(x*x + y*y) - {}) + max(0, abs(z) - {}))", bridge_size,
                        sizes.growth, a, z_rim)
          : fmt::format("{}", sizes.size_max);
  const int field = gmsh::model::mesh::field::add("MathEval");
  gmsh::model::mesh::field::setString(
      field, "F",
      fmt::format("min({}, min({}, min({}, {})))", sizes.size_max, neck, rim, bridge_cap));
  gmsh::model::mesh::field::setAsBackgroundMesh(field);
  gmsh::option::setNumber("Mesh.MeshSizeMax", sizes.size_max);
  gmsh::model::mesh::generate(3);
  return finish_second_order(volume_regions, geometry.grain_radius);
}
}  // namespace

Mesh mesh_cylinder(double radius, double length, double element_size) {
  start_model("cylinder");
  const int c = gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, length, radius);
  gmsh::model::occ::synchronize();
  gmsh::option::setNumber("Mesh.MeshSizeMax", element_size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", element_size);
  gmsh::model::mesh::generate(3);
  return finish_second_order({{c, 0}}, 1.0);
}

Mesh mesh_box(double lx, double ly, double lz, double element_size) {
  start_model("box");
  const int b = gmsh::model::occ::addBox(0, 0, 0, lx, ly, lz);
  gmsh::model::occ::synchronize();
  gmsh::option::setNumber("Mesh.MeshSizeMax", element_size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", element_size);
  gmsh::model::mesh::generate(3);
  return finish_second_order({{b, 0}}, 1.0);
}

}  // namespace micpdem::unitcell
