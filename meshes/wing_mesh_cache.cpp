// Reuse of the wing mesh between models that differ only in properties; see wing_mesh_cache.hpp.
#include "meshes/wing_mesh_cache.hpp"

#include <atomic>
#include <cstdio>
#include <deque>
#include <mutex>

namespace halewing::meshes {
namespace {

struct Entry {
  std::string key;
  WingGeometry geometry;
};

std::mutex g_mutex;
std::deque<Entry> g_entries;
WingMeshCacheStats g_stats;

std::atomic<bool> g_enabled{true};

bool cache_enabled() { return g_enabled.load(); }

void add(std::string& s, const char* name, double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%s=%a;", name, v);  // hexadecimal: exact
  s += b;
}

}  // namespace

std::string mesh_key(const WingParams& p, const std::string& source) {
  std::string s = "source=" + source + ";";
  add(s, "span", p.span);
  add(s, "chord", p.chord);
  add(s, "with_ribs", p.with_ribs);
  add(s, "with_balsa", p.with_balsa);
  add(s, "spar_axis", p.spar_axis_chord_fraction);
  add(s, "spar_model", double(int(p.spar_model)));
  add(s, "spar_width", p.spar_width);
  add(s, "spar_thickness", p.spar_thickness);  // the balsa's slot, also for a shell spar
  add(s, "step_depth", p.step_depth);
  add(s, "notch_length", p.notch_length);
  add(s, "notches_per_bay", p.notches_per_bay);
  add(s, "rib_model", double(int(p.rib_model)));
  add(s, "rib_count", p.rib_count);
  const bool solid_ribs = p.with_ribs && p.rib_model == PartModel::Solid;
  add(s, "rib_thickness", solid_ribs ? p.rib_thickness : 0.0);  // shell ribs: a section property only
  add(s, "balsa_bond", double(int(p.balsa_bond)));
  add(s, "balsa_rib_bond", double(int(p.balsa_rib_bond)));
  add(s, "clamp_balsa_at_root", p.clamp_balsa_at_root);
  add(s, "balsa_segments", double(int(p.balsa_segments)));
  add(s, "corner_points", p.corner_points);
  add(s, "order", p.order);
  add(s, "span_size", p.span_size);
  add(s, "width_elements", p.width_elements);
  add(s, "thickness_elements", p.thickness_elements);
  add(s, "section_size", p.section_size);
  add(s, "nose_elements", p.nose_elements);
  add(s, "nose_fraction", p.nose_fraction);
  return s;
}

bool find_wing_geometry(const std::string& key, WingGeometry& out) {
  if (!cache_enabled()) return false;
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const Entry& e : g_entries)
    if (e.key == key) {
      out = e.geometry;
      ++g_stats.hits;
      return true;
    }
  ++g_stats.misses;
  return false;
}

void store_wing_geometry(const std::string& key, const WingGeometry& g) {
  if (!cache_enabled()) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const Entry& e : g_entries)
    if (e.key == key) return;
  g_entries.push_back({key, g});
  while (int(g_entries.size()) > kWingMeshCacheSize) g_entries.pop_front();
}

void set_wing_mesh_cache_enabled(bool enabled) { g_enabled.store(enabled); }

WingMeshCacheStats wing_mesh_cache_stats() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_stats;
}

}  // namespace halewing::meshes
