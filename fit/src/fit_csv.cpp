// The tidy results CSV is simple (a header, one record per line, RFC 4180 quoting, no line breaks
// inside fields) and none of the project's Debian dependencies reads CSV, so it is read here: a
// few dozen lines that also let every error name the file, line and column.

#include "epobvh/fit/fit_csv.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <tuple>

#include "epobvh/core/error.h"

namespace epobvh {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// Fields of one record. Quoted fields may hold commas and doubled quotes ("").
std::vector<std::string> split_record(std::string_view line, const std::string& where) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    std::string field;
    const std::size_t start = line.find_first_not_of(" \t", i);
    if (start != std::string_view::npos && line[start] == '"') {
      std::size_t j = start + 1;
      while (true) {
        if (j >= line.size())
          throw InputError(
              fmt::format("{}, field {}: unterminated quoted field", where, fields.size() + 1));
        if (line[j] == '"') {
          if (j + 1 < line.size() && line[j + 1] == '"') {
            field += '"';
            j += 2;
            continue;
          }
          break;
        }
        field += line[j++];
      }
      i = line.find_first_not_of(" \t", j + 1);
      if (i != std::string_view::npos && line[i] != ',')
        throw InputError(
            fmt::format("{}, field {}: text after the closing quote", where, fields.size() + 1));
    } else {
      const std::size_t comma = line.find(',', i);
      field = trim(line.substr(i, comma == std::string_view::npos ? comma : comma - i));
      i = comma;
    }
    fields.push_back(std::move(field));
    if (i == std::string_view::npos) return fields;
    ++i;  // past the comma
  }
}

struct Columns {
  std::map<std::string, std::size_t> index;
  std::size_t count = 0;
  std::optional<std::size_t> find(const std::string& name) const {
    const auto it = index.find(name);
    return it == index.end() ? std::nullopt : std::optional<std::size_t>(it->second);
  }
};

Columns read_header(const std::vector<std::string>& fields, const std::string& path,
                    const FitTargetColumn& target) {
  Columns c;
  c.count = fields.size();
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (!c.index.emplace(fields[i], i).second)
      throw InputError(
          fmt::format("{}:1, column {}: duplicate column name '{}'", path, i + 1, fields[i]));
  for (const char* required : {"scene", "rays", "sah", "epo", target.column})
    if (!c.find(required))
      throw InputError(fmt::format("{}:1: missing column '{}' (needs scene, rays, sah, epo, {}){}",
                                   path, required, target.column,
                                   required == target.column ? target.hint : ""));
  return c;
}

double number(const std::vector<std::string>& fields, std::size_t column, const char* name,
              const std::string& where) {
  const std::string& text = fields[column];
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() ||
      !std::isfinite(value))
    throw InputError(fmt::format("{}, column {} ({}): '{}' is not a finite number", where,
                                 column + 1, name, text));
  return value;
}

}  // namespace

const char* to_string(FitTarget target) { return target == FitTarget::time ? "time" : "counts"; }

FitTargetColumn target_column(FitTarget target) {
  if (target == FitTarget::time)
    return {"time_per_ray_1t_s", 1e9,
            " (the time of the timing kernel: run the experiment with [timing] repeats > 0)"};
  return {"m_mean", 1, ""};
}

std::vector<FitGroup> read_fit_groups_csv(const std::string& path, FitTarget fit_target,
                                          const std::vector<std::string>& terms) {
  const FitTargetColumn target = target_column(fit_target);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the fit input", path));
  std::string line;
  if (!std::getline(in, line)) throw InputError(fmt::format("{}: empty file, no header", path));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const Columns c = read_header(split_record(line, path + ":1"), path, target);
  const std::size_t scene_c = *c.find("scene"), rays_c = *c.find("rays"), sah_c = *c.find("sah"),
                    epo_c = *c.find("epo"), m_c = *c.find(target.column);
  const std::optional<std::size_t> weight_c = c.find("weight"), tree_c = c.find("tree");
  const std::optional<std::size_t> refs_c = c.find("refs"), triangles_c = c.find("triangles");
  const std::optional<std::size_t> seed_c = c.find("ray_seed");
  std::vector<std::size_t> term_c;
  for (const std::string& t : terms) {
    const auto found = c.find(t);
    if (!found) throw InputError(fmt::format("{}:1: no column '{}' for the term {}", path, t, t));
    term_c.push_back(*found);
  }

  std::vector<FitGroup> groups;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> group_of;
  for (std::size_t number_of_line = 2; std::getline(in, line); ++number_of_line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const std::string where = fmt::format("{}:{}", path, number_of_line);
    const std::vector<std::string> f = split_record(line, where);
    if (f.size() != c.count)
      throw InputError(fmt::format("{}: {} fields, the header has {}", where, f.size(), c.count));
    FitRow r;
    r.sah = number(f, sah_c, "sah", where);
    r.epo = number(f, epo_c, "epo", where);
    if (f[m_c].empty() && *target.hint)
      throw InputError(
          fmt::format("{}, column {} ({}): empty{}", where, m_c + 1, target.column, target.hint));
    r.m = number(f, m_c, target.column, where) * target.scale;
    if (weight_c) r.weight = number(f, *weight_c, "weight", where);
    for (std::size_t j = 0; j < terms.size(); ++j)
      r.terms.push_back(number(f, term_c[j], terms[j].c_str(), where));
    if (refs_c && triangles_c)
      r.split_references =
          number(f, *refs_c, "refs", where) > number(f, *triangles_c, "triangles", where);
    r.label = tree_c ? f[*tree_c] : where;
    const std::string seed = seed_c ? f[*seed_c] : std::string();
    const auto [it, added] = group_of.try_emplace({f[scene_c], f[rays_c], seed}, groups.size());
    if (added) groups.push_back({f[scene_c], f[rays_c], seed, {}});
    groups[it->second].rows.push_back(std::move(r));
  }
  if (groups.empty()) throw InputError(fmt::format("{}: no rows after the header", path));
  return groups;
}

std::vector<FitRow> read_fit_rows_csv(const std::string& path, const std::string& scene,
                                      const std::string& rays, FitTarget target,
                                      const std::vector<std::string>& terms,
                                      const std::string& ray_seed) {
  std::vector<FitGroup> groups = read_fit_groups_csv(path, target, terms);
  std::set<std::string> scenes, ray_types;
  std::vector<FitGroup*> matching;
  for (FitGroup& g : groups) {
    if (g.scene == scene && g.rays == rays && (ray_seed.empty() || g.ray_seed == ray_seed))
      matching.push_back(&g);
    scenes.insert(g.scene);
    ray_types.insert(g.rays);
  }
  if (matching.size() == 1) return std::move(matching.front()->rows);
  if (matching.empty())
    throw InputError(fmt::format("{}: no row has scene '{}' and rays '{}'{} (scenes: {}; rays: {})",
                                 path, scene, rays,
                                 ray_seed.empty() ? "" : fmt::format(" and ray_seed {}", ray_seed),
                                 fmt::join(scenes, ", "), fmt::join(ray_types, ", ")));
  std::vector<std::string> seeds;
  for (const FitGroup* g : matching) seeds.push_back(g->ray_seed);
  throw InputError(
      fmt::format("{}: scene '{}' has {} ray sets of rays '{}' (ray_seed {}): name one", path,
                  scene, matching.size(), rays, fmt::join(seeds, ", ")));
}

}  // namespace epobvh
