#pragma once
// Parts and single poses made in code for the design tests.
#include <string>
#include <vector>

#include "fingerforge/design/search.hpp"

namespace fingerforge::test {

// A mesh (mm, in the file's frame) prepared as the job's part `name` ("NAME.stl"): mass in g,
// µ, and the reader's load options (up, rotation, COM).
inline PreparedPart prepared_mesh(const std::string& name, TriangleMesh mesh, const Job& job, double mass_g = 100,
                                  double friction = 0.6, const LoadOptions& load = {}) {
  RawGeometry raw;
  raw.mesh = std::move(mesh);
  PartSpec spec;
  spec.name = name;
  spec.file = name + ".stl";
  spec.mass_g = mass_g;
  spec.friction = friction;
  spec.load = load;
  return prepare_part(spec, make_part(std::move(raw), spec.file, FileFormat::stl, spec.load), job);
}

// The whole outcome of the job's first pose (θ and y_o index 0, the first design): a search
// result keeps only the check of a rejected pose, its depths go to the store.
inline PoseOutcome first_pose_outcome(const PreparedPart& p, const Job& job) {
  const PoseGrid grid = make_grid(job.grasp_space);
  SearchWorkspace ws;
  std::vector<std::vector<PoseOutcome>> slab;
  evaluate_theta(p, job, grid, 0, ws, slab);
  return slab.at(0).at(0);
}

}  // namespace fingerforge::test
