// SAH, exact EPO with its per-node terms, ray sets and the counting traversal, per ray.

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "bindings.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/metrics/camera.h"
#include "epobvh/metrics/epo.h"
#include "epobvh/metrics/rays.h"
#include "epobvh/metrics/sah.h"
#include "epobvh/metrics/trace.h"
#include "epobvh/metrics/wide_metrics.h"

namespace epobvh::python {

namespace {

using Rows = py::array_t<float, py::array::c_style | py::array::forcecast>;

// A tree measured on another scene than its own would give numbers that mean nothing, and the
// library can tell only where the triangle count differs.
void check_same_scene(const Scene& scene, const Tree& tree) {
  if (tree.scene_fingerprint != fingerprint(scene.triangles))
    throw InputError(
        fmt::format("the tree was built for another scene than {} ({} triangles now, "
                    "{} in the tree)",
                    scene.name, scene.triangles.size(), tree.bvh.triangle_count));
}

template <typename T>
py::array_t<T> copy(const std::vector<T>& v) {
  return py::array_t<T>(py::ssize_t(v.size()), v.data());
}

// EpoResult and the per-node terms it leaves to the caller (c_n, the contribution).
struct Epo {
  EpoResult r;
  std::vector<double> c_n, contribution;
};

Epo run_epo(const Scene& scene, const Tree& tree, double ct, double ci, int threads) {
  check_same_scene(scene, tree);
  if (tree.wide)
    throw InputError("epo() gives per-node terms of binary trees; use wide_epo() for a wide tree");
  py::gil_scoped_release release;
  ThreadLimit limit(threads);
  Epo e{epo(tree.bvh, scene.triangles, {{ct, ci}, 0, 0}), {}, {}};
  for (std::size_t i = 0; i < tree.bvh.nodes.size(); ++i) {
    e.c_n.push_back(epo_node_cost(tree.bvh.nodes[i], e.r.cost));
    e.contribution.push_back(e.r.surface_area > 0 ? e.c_n[i] * e.r.node_area[i] / e.r.surface_area
                                                  : 0.0);
  }
  return e;
}

py::array depth_terms(const auto& by_depth) {
  py::array_t<double> a({py::ssize_t(by_depth.size()), py::ssize_t(2)});
  for (std::size_t d = 0; d < by_depth.size(); ++d) {
    a.mutable_at(d, 0) = by_depth[d].inner;
    a.mutable_at(d, 1) = by_depth[d].leaves;
  }
  return a;
}

// One traced set: per-ray counts and hits, as arrays.
struct Traced {
  std::string kind;
  TraceCounts counts;
  CostConstants cost;
};

py::array_t<std::uint32_t> count_column(const Traced& t, std::uint32_t RayCounts::*field) {
  py::array_t<std::uint32_t> a(py::ssize_t(t.counts.counts.size()));
  for (std::size_t i = 0; i < t.counts.counts.size(); ++i)
    a.mutable_at(i) = t.counts.counts[i].*field;
  return a;
}

// Ray rows of 8 float32 (org, tmin, dir, tmax: the Ray layout), or org and dir arrays of (n, 3).
RaySet user_rays(const py::array& rows, bool any) {
  if (rows.ndim() != 2 || rows.shape(1) != 8)
    throw InputError("rays: expected an array of shape (n, 8): org, tmin, dir, tmax per ray");
  const Rows a = Rows::ensure(rows);
  RaySet set;
  set.kind = any ? RayKind::ao : RayKind::diffuse;
  set.rays.resize(a.shape(0));
  std::memcpy(static_cast<void*>(set.rays.data()), a.data(), set.rays.size() * sizeof(Ray));
  check_rays(set, "rays");
  return set;
}

RaySet org_dir_rays(const py::array& org, const py::array& dir, float tmin, float tmax, bool any) {
  const Rows o = Rows::ensure(org), d = Rows::ensure(dir);
  if (o.ndim() != 2 || o.shape(1) != 3 || d.ndim() != 2 || d.shape(1) != 3 ||
      o.shape(0) != d.shape(0))
    throw InputError("org, dir: expected two arrays of shape (n, 3)");
  py::array_t<float> rows({o.shape(0), py::ssize_t(8)});
  for (py::ssize_t i = 0; i < o.shape(0); ++i) {
    float* r = rows.mutable_data(i, 0);
    for (int k = 0; k < 3; ++k) r[k] = o.at(i, k), r[4 + k] = d.at(i, k);
    r[3] = tmin, r[7] = tmax;
  }
  return user_rays(rows, any);
}

py::array set_rows(const RaySet& set) {
  py::array_t<float> a({py::ssize_t(set.rays.size()), py::ssize_t(8)});
  std::memcpy(a.mutable_data(), set.rays.data(), set.rays.size() * sizeof(Ray));
  return a;
}

std::vector<Traced> trace_sets(const Scene& scene, const Tree& tree,
                               const std::vector<RaySet>& sets, double ct, double ci, int threads) {
  check_same_scene(scene, tree);
  py::gil_scoped_release release;
  ThreadLimit limit(threads);
  std::vector<Traced> out;
  if (tree.wide) {
    const WideTraverser traverser(*tree.wide, scene.triangles);
    for (const RaySet& s : sets) out.push_back({to_string(s.kind), trace(traverser, s), {ct, ci}});
    return out;
  }
  const Traverser traverser(tree.bvh, scene.triangles);
  for (const RaySet& s : sets) out.push_back({to_string(s.kind), trace(traverser, s), {ct, ci}});
  return out;
}

// The CLI's camera rule: `camera` (text or "outside"), else the scene file's sidecar, else the
// outside view; read only when there are primary rays.
std::vector<RaySet> generated(const Scene& scene, const std::string& spec, std::uint64_t seed,
                              const std::string& camera) {
  const auto specs = parse_ray_spec(spec);
  RayOptions options;
  options.seed = seed;
  py::gil_scoped_release release;
  if (!camera.empty() || std::any_of(specs.begin(), specs.end(), [](const RaySetSpec& s) {
        return s.kind == RayKind::primary;
      })) {
    const Boxf bounds = summarize(scene).bounds;
    options.camera = choose_camera({camera, "camera", ""}, scene.name, bounds);
    options.has_camera = !(options.camera == default_camera(bounds));  // as the CLI's
  }
  return generate_rays(scene.triangles, specs, options);
}

py::object trace_any(const Scene& scene, const Tree& tree, const py::object& rays,
                     const py::object& org, const py::object& dir, float tmin, float tmax,
                     bool any_hit, std::uint64_t seed, const std::string& camera, double ct,
                     double ci, int threads) {
  if (py::isinstance<py::str>(rays))
    return py::cast(trace_sets(
        scene, tree, generated(scene, rays.cast<std::string>(), seed, camera), ct, ci, threads));
  if (!camera.empty()) throw InputError("camera= needs rays given as a spec string");
  RaySet set;
  if (!rays.is_none())
    set = user_rays(rays.cast<py::array>(), any_hit);
  else if (!org.is_none() && !dir.is_none())
    set = org_dir_rays(org.cast<py::array>(), dir.cast<py::array>(), tmin, tmax, any_hit);
  else
    throw InputError("give rays (a spec string or an (n, 8) array), or org and dir");
  return py::cast(trace_sets(scene, tree, {set}, ct, ci, threads).front());
}

py::list ray_sets(const std::vector<RaySet>& sets) {
  py::list l;
  for (const RaySet& s : sets) l.append(py::make_tuple(to_string(s.kind), set_rows(s)));
  return l;
}

}  // namespace

void bind_metrics(py::module_& m) {
  const CostConstants c;
  m.def(
      "sah",
      [](const Tree& t, double ct, double ci) {
        return t.wide ? wide_sah(*t.wide, {ct, ci}) : sah(t.bvh, {ct, ci});
      },
      py::arg("tree"), py::kw_only(), py::arg("ct") = c.c_t, py::arg("ci") = c.c_i);
  m.def(
      "tree_stats",
      [](const Tree& t, double ct, double ci) {
        if (t.wide) {
          const WideTreeStats w = wide_tree_stats(*t.wide, {ct, ci});
          return py::dict(py::arg("sah") = w.sah, py::arg("width") = t.wide->width,
                          py::arg("nodes") = w.nodes, py::arg("leaves") = w.leaves,
                          py::arg("refs") = w.refs, py::arg("mean_children") = w.mean_children,
                          py::arg("max_depth") = w.max_depth, py::arg("leaf_sizes") = w.leaf_sizes);
        }
        const TreeStats s = tree_stats(t.bvh, {ct, ci});
        return py::dict(py::arg("sah") = s.sah, py::arg("nodes") = s.nodes,
                        py::arg("inner") = s.inner, py::arg("leaves") = s.leaves,
                        py::arg("refs") = s.refs, py::arg("max_depth") = s.max_depth,
                        py::arg("mean_leaf_depth") = s.mean_leaf_depth,
                        py::arg("leaf_sizes") = s.leaf_sizes,
                        py::arg("sah_by_depth") = depth_terms(s.sah_by_depth));
      },
      py::arg("tree"), py::kw_only(), py::arg("ct") = c.c_t, py::arg("ci") = c.c_i);

  py::class_<Epo>(m, "EpoResult", "Exact EPO and its terms, per node by node index")
      .def_property_readonly("epo", [](const Epo& e) { return e.r.epo; })
      .def_property_readonly("inner", [](const Epo& e) { return e.r.inner; })
      .def_property_readonly("leaves", [](const Epo& e) { return e.r.leaves; })
      .def_property_readonly("surface_area", [](const Epo& e) { return e.r.surface_area; })
      .def_property_readonly("by_depth", [](const Epo& e) { return depth_terms(e.r.by_depth); })
      .def_property_readonly("node_area", [](const Epo& e) { return copy(e.r.node_area); })
      .def_property_readonly("node_cost", [](const Epo& e) { return copy(e.c_n); })
      .def_property_readonly("contribution", [](const Epo& e) { return copy(e.contribution); })
      .def("__float__", [](const Epo& e) { return e.r.epo; })
      .def("__repr__", [](const Epo& e) { return fmt::format("<epobvh.EpoResult {}>", e.r.epo); });
  m.def(
      "wide_epo",
      [](const Scene& scene, const Tree& t, double ct, double ci, int threads) {
        check_same_scene(scene, t);
        if (!t.wide) throw InputError("wide_epo() needs a wide tree (build with width=4 or 8)");
        WideEpoResult r;
        {
          py::gil_scoped_release release;
          ThreadLimit limit(threads);
          r = wide_epo(*t.wide, scene.triangles, {ct, ci});
        }
        return py::dict(py::arg("epo") = r.epo, py::arg("inner") = r.inner,
                        py::arg("leaves") = r.leaves, py::arg("surface_area") = r.surface_area);
      },
      py::arg("scene"), py::arg("tree"), py::kw_only(), py::arg("ct") = c.c_t,
      py::arg("ci") = c.c_i, py::arg("threads") = 0);
  m.def("epo", &run_epo, py::arg("scene"), py::arg("tree"), py::kw_only(), py::arg("ct") = c.c_t,
        py::arg("ci") = c.c_i, py::arg("threads") = 0);

  py::class_<Traced>(m, "TraceResult", "Per-ray counts and hits of one traced ray set")
      .def_readonly("kind", &Traced::kind)
      .def("__len__", [](const Traced& t) { return t.counts.counts.size(); })
      .def_property_readonly("inner",
                             [](const Traced& t) { return count_column(t, &RayCounts::inner); })
      .def_property_readonly("leaves",
                             [](const Traced& t) { return count_column(t, &RayCounts::leaves); })
      .def_property_readonly("tris",
                             [](const Traced& t) { return count_column(t, &RayCounts::tris); })
      .def_property_readonly("t", [](const Traced& t) { return copy(t.counts.t); })
      .def_property_readonly("triangle", [](const Traced& t) { return copy(t.counts.triangle); })
      .def_property_readonly("hit",
                             [](const Traced& t) {
                               py::array_t<bool> a(py::ssize_t(t.counts.triangle.size()));
                               for (std::size_t i = 0; i < t.counts.triangle.size(); ++i)
                                 a.mutable_at(i) = t.counts.triangle[i] != UINT32_MAX;
                               return a;
                             })
      .def_property_readonly("cost",
                             [](const Traced& t) { return copy(ray_costs(t.counts, t.cost)); })
      .def_property_readonly("seconds", [](const Traced& t) { return t.counts.seconds; });

  m.def("trace", &trace_any, py::arg("scene"), py::arg("tree"), py::arg("rays") = py::none(),
        py::kw_only(), py::arg("org") = py::none(), py::arg("dir") = py::none(),
        py::arg("tmin") = 0.0f, py::arg("tmax") = std::numeric_limits<float>::infinity(),
        py::arg("any_hit") = false, py::arg("seed") = 1, py::arg("camera") = "",
        py::arg("ct") = c.c_t, py::arg("ci") = c.c_i, py::arg("threads") = 0);
  m.def(
      "generate_rays",
      [](const Scene& s, const std::string& spec, std::uint64_t seed, const std::string& camera) {
        return ray_sets(generated(s, spec, seed, camera));
      },
      py::arg("scene"), py::arg("spec"), py::kw_only(), py::arg("seed") = 1, py::arg("camera") = "",
      "The CLI's ray sets: a list of (kind, (n, 8) float32 rows of org, tmin, dir, tmax); the "
      "primary camera is `camera` (parse_camera text or \"outside\"), else the scene file's "
      "sidecar SCENE.camera, else outside the bounds");
  m.def(
      "load_rays", [](const std::string& path) { return ray_sets(read_rays(path).sets); },
      py::arg("path"), "A ray file (--save-rays): a list of (kind, rows) as generate_rays");
}

}  // namespace epobvh::python
