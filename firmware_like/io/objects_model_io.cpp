#include "firmware_like/io/objects_model_io.hpp"

#include <cerrno>
#include <cmath>
#include <type_traits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "firmware_like/io/yaml_fields.hpp"
#include "firmware_like/io/yaml_lite.hpp"
#include "hal/common/excerpt.hpp"

namespace taskrec::io {

namespace {

bool fail(std::string& error, const std::string& path, int line, const std::string& what) {
  error = path + ":" + std::to_string(line) + ": " + what;
  return false;
}

// A scalar as a number; `why` says what is wrong (a NUL byte, NaN, out of a double's range, not a number).
bool scalar_number(const io::YamlNode& n, double& out, std::string& why) {
  if (!n.is_scalar()) {
    why = "a list or mapping, not a number";
    return false;
  }
  return scalar_to_number(n.scalar, false, out, why);
}

template <typename T>
bool numbers(const io::YamlNode& root, const char* key, std::size_t expected, std::vector<T>& out,
             const std::string& path, std::string& error) {
  const io::YamlNode* n = root.find(key);
  if (!n) return fail(error, path, root.line, std::string("missing `") + key + "`");
  if (!n->is_sequence()) return fail(error, path, n->line, std::string("`") + key + "` is not a list");
  if (expected != static_cast<std::size_t>(-1) && n->items.size() != expected)
    return fail(error, path, n->line,
                std::string("`") + key + "` has " + std::to_string(n->items.size()) + " values, expected " +
                    std::to_string(expected));
  out.clear();
  out.reserve(n->items.size());
  for (const io::YamlNode& item : n->items) {
    double v = 0;
    std::string why;
    if (!scalar_number(item, v, why)) return fail(error, path, item.line, std::string("`") + key + "`: " + why);
    if constexpr (std::is_integral_v<T>) {
      if (v < 0 || v > 4294967295.0 || v != static_cast<double>(static_cast<long long>(v)))
        return fail(error, path, item.line, std::string("`") + key + "`: `" + hal::excerpt(item.scalar) + "` is not an index");
    } else {
      // Stored as float: a value beyond float's range would become infinite.
      if (std::fabs(v) > static_cast<double>(std::numeric_limits<T>::max()))
        return fail(error, path, item.line, std::string("`") + key + "`: `" + hal::excerpt(item.scalar) +
                                                "` is beyond the range of a float");
    }
    out.push_back(static_cast<T>(v));
  }
  return true;
}

bool number(const io::YamlNode& root, const char* key, double lo, double hi, double& out, const std::string& path,
            std::string& error) {
  const io::YamlNode* n = root.find(key);
  if (!n) return fail(error, path, root.line, std::string("missing `") + key + "`");
  std::string why;
  if (!scalar_number(*n, out, why) || out < lo || out > hi)
    return fail(error, path, n->line, std::string("`") + key + "` must be a number in [" + std::to_string(lo) + ", " +
                                          std::to_string(hi) + "]");
  return true;
}

void write_list(std::ostream& os, const char* key, const float* v, std::size_t n, std::size_t per_line) {
  os << key << ": [";
  char buf[32];
  for (std::size_t i = 0; i < n; ++i) {
    if (i) os << (i % per_line ? ", " : ",\n  ");
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v[i]));
    os << buf;
  }
  os << "]\n";
}

}  // namespace

bool load_objects_model(const std::string& path, objects::ObjectModel& m, std::string& error) {
  io::YamlNode root;
  if (!io::load_yaml_file(path, root, error)) return false;
  if (!root.is_map()) return fail(error, path, 1, "the model is not a mapping");
  // A misspelt or foreign key must not be ignored: every key is one this reader knows.
  YamlFields fields(path, error);
  if (!fields.mapping(root, "the objects model",
                      {"classes", "descriptor", "dims", "kernel", "gamma", "probability_power", "unknown_distance",
                       "mean", "scale", "centre_forward", "centre_up", "rho", "platt_a", "platt_b", "begin", "sv_index", "alpha",
                       "support_vectors"}))
    return false;
  m = objects::ObjectModel{};
  const io::YamlNode* classes = root.find("classes");
  if (!classes || !classes->is_sequence()) return fail(error, path, root.line, "missing list `classes`");
  if (classes->items.size() < 2 || classes->items.size() > capacity::kMaxObjectClasses)
    return fail(error, path, classes->line, "`classes` must list 2 to " + std::to_string(capacity::kMaxObjectClasses) +
                                                " names (capacity::kMaxObjectClasses)");
  m.classes = classes->items.size();
  for (std::size_t k = 0; k < m.classes; ++k) {
    const std::string& s = classes->items[k].scalar;
    if (!classes->items[k].is_scalar() || s.empty() || s.size() >= capacity::kMaxNameLength ||
        s.find('\0') != std::string::npos)
      return fail(error, path, classes->items[k].line, "a class name must have 1 to 47 characters");
    for (std::size_t j = 0; j < k; ++j) {
      if (classes->items[j].scalar == s)
        return fail(error, path, classes->items[k].line, "class `" + s + "` is listed twice (also line " +
                                                             std::to_string(classes->items[j].line) + ")");
    }
    std::memcpy(m.names[k], s.c_str(), s.size() + 1);
  }
  const io::YamlNode* d = root.find("descriptor");
  if (!d || !d->is_map()) return fail(error, path, root.line, "missing mapping `descriptor`");
  if (!fields.mapping(*d, "descriptor",
                      {"voxel_m", "radius_voxels", "min_neighbours", "edge_radius_m", "plane_radius_m", "sphere_ratio"}))
    return false;
  double v = 0;
  if (!number(*d, "voxel_m", 0.003, 0.05, v, path, error)) return false;
  m.descriptor.voxel_m = static_cast<float>(v);
  if (!number(*d, "radius_voxels", 1, 3, v, path, error)) return false;
  m.descriptor.radius_voxels = static_cast<int>(v);
  if (!number(*d, "min_neighbours", 3, 343, v, path, error)) return false;
  m.descriptor.min_neighbours = static_cast<std::uint32_t>(v);
  if (!number(*d, "edge_radius_m", 1e-4, 1, v, path, error)) return false;
  m.descriptor.edge_radius_m = static_cast<float>(v);
  if (!number(*d, "plane_radius_m", 1e-4, 10, v, path, error)) return false;
  m.descriptor.plane_radius_m = static_cast<float>(v);
  if (!number(*d, "sphere_ratio", 1, 100, v, path, error)) return false;
  m.descriptor.sphere_ratio = static_cast<float>(v);
  if (!number(root, "dims", objects::kDescriptorLength, objects::kDescriptorLength, v, path, error)) return false;
  objects::SvmModel& s = m.svm;
  s.classes = m.classes;
  s.dims = static_cast<std::size_t>(v);
  const io::YamlNode* kernel = root.find("kernel");
  if (!kernel || !(kernel->scalar == "rbf" || kernel->scalar == "linear"))
    return fail(error, path, kernel ? kernel->line : root.line, "`kernel` must be rbf or linear");
  s.kernel = kernel->scalar == "rbf" ? objects::SvmKernel::kRbf : objects::SvmKernel::kLinear;
  if (!number(root, "gamma", 0, 1e6, v, path, error)) return false;
  s.gamma = static_cast<float>(v);
  if (!number(root, "probability_power", 0.01, 100, v, path, error)) return false;
  s.power = static_cast<float>(v);
  // Optional: a model without it never says unknown.
  if (root.find("unknown_distance")) {
    if (!number(root, "unknown_distance", 0, 1e6, v, path, error)) return false;
    s.unknown_distance = static_cast<float>(v);
  }
  const std::size_t pairs = s.pairs();
  std::vector<float> fwd, up;
  if (!numbers(root, "mean", s.dims, s.mean, path, error) || !numbers(root, "scale", s.dims, s.scale, path, error) ||
      !numbers(root, "centre_forward", m.classes, fwd, path, error) ||
      !numbers(root, "centre_up", m.classes, up, path, error) || !numbers(root, "rho", pairs, s.rho, path, error) ||
      !numbers(root, "platt_a", pairs, s.platt_a, path, error) ||
      !numbers(root, "platt_b", pairs, s.platt_b, path, error) ||
      !numbers(root, "begin", pairs + 1, s.begin, path, error) ||
      !numbers(root, "sv_index", static_cast<std::size_t>(-1), s.sv_index, path, error) ||
      !numbers(root, "alpha", s.sv_index.size(), s.alpha, path, error) ||
      !numbers(root, "support_vectors", static_cast<std::size_t>(-1), s.support, path, error))
    return false;
  for (std::size_t k = 0; k < m.classes; ++k) m.centre_forward[k] = fwd[k], m.centre_up[k] = up[k];
  objects::SvmClassifier check;
  const Status st = check.configure(s);
  if (st != Status::kOk)
    return fail(error, path, root.line,
                std::string("the SVM arrays are inconsistent or exceed a capacity (") + to_string(st) +
                    "): support_vectors a multiple of dims, at most " + std::to_string(capacity::kMaxSupportVectors) +
                    " of them, begin from 0 to the length of alpha, every sv_index in range");
  return true;
}

bool write_objects_model(const std::string& path, const objects::ObjectModel& m, const std::string& comment,
                         std::string& error) {
  std::ostringstream os;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
  os << "classes: [";
  for (std::size_t k = 0; k < m.classes; ++k) os << (k ? ", " : "") << m.names[k];
  os << "]\n";
  os << "# The descriptor (algo/objects/descriptor.hpp): voxel edge m, neighbourhood radius in voxels, fewest\n"
        "# neighbours of a surface voxel, radius-of-curvature thresholds m (edge below, plane above), sphere r_max / r_min.\n";
  os << "descriptor:\n  voxel_m: " << m.descriptor.voxel_m << "\n  radius_voxels: " << m.descriptor.radius_voxels
     << "\n  min_neighbours: " << m.descriptor.min_neighbours << "\n  edge_radius_m: " << m.descriptor.edge_radius_m
     << "\n  plane_radius_m: " << m.descriptor.plane_radius_m << "\n  sphere_ratio: " << m.descriptor.sphere_ratio << "\n";
  const objects::SvmModel& s = m.svm;
  os << "# The SVM (algo/objects/svm.hpp): descriptor length, kernel, RBF gamma per standardised unit^2.\n";
  os << "dims: " << s.dims << "\nkernel: " << (s.kernel == objects::SvmKernel::kRbf ? "rbf" : "linear") << "\n";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(s.gamma));
  os << "gamma: " << buf << "\n";
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(s.power));
  os << "# The coupled probabilities' power t, p_i^t / sum p_j^t, fitted on cross-validated views.\n";
  os << "probability_power: " << buf << "\n";
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(s.unknown_distance));
  os << "# A descriptor farther than this from every support vector (standardised units) is none of the classes,\n"
        "# `unknown`; 0: never. Set from held-out views.\n";
  os << "unknown_distance: " << buf << "\n";
  os << "# Standardisation, x' = (x - mean) * scale.\n";
  write_list(os, "mean", s.mean.data(), s.mean.size(), 8);
  write_list(os, "scale", s.scale.data(), s.scale.size(), 8);
  os << "# Object centre minus the centroid of its visible points, m, per class (the tracker's start).\n";
  write_list(os, "centre_forward", m.centre_forward, m.classes, 16);
  write_list(os, "centre_up", m.centre_up, m.classes, 16);
  os << "# Per class pair (0,1), (0,2) .. (1,2) ..: f = sum alpha K(sv, x) - rho, class i when f > 0;\n"
        "# P(i | i or j) = 1 / (1 + exp(platt_a f + platt_b)); the pair's entries are begin[p] .. begin[p+1]-1.\n";
  write_list(os, "rho", s.rho.data(), s.rho.size(), 8);
  write_list(os, "platt_a", s.platt_a.data(), s.platt_a.size(), 8);
  write_list(os, "platt_b", s.platt_b.data(), s.platt_b.size(), 8);
  std::vector<float> begin(s.begin.begin(), s.begin.end()), index(s.sv_index.begin(), s.sv_index.end());
  write_list(os, "begin", begin.data(), begin.size(), 16);
  write_list(os, "sv_index", index.data(), index.size(), 16);
  write_list(os, "alpha", s.alpha.data(), s.alpha.size(), 8);
  os << "# Support vectors, standardised, `dims` values each, one after the other.\n";
  write_list(os, "support_vectors", s.support.data(), s.support.size(), s.dims);
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    error = path + ": cannot write";
    return false;
  }
  out << os.str();
  if (!out) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace taskrec::io
