#include "engine/warp/keyframe_reflections.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <utility>

namespace wt {

namespace {

constexpr int kMinLevel = -30, kMaxLevel = 30;
// Cells further than this from the origin (in cells) are not indexed: a point that far
// is not a scene's (and the cell index must stay exact in a double).
constexpr double kMaxCell = 1e12;

// The level whose cells are at least 2 f wide: ceil(log2(2 f)).
int level_of(float footprint) {
  int e = 0;
  const double m = std::frexp(2.0 * static_cast<double>(footprint), &e);  // 2f = m 2^e
  const int level = m > 0.5 ? e : e - 1;
  return std::clamp(level, kMinLevel, kMaxLevel);
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Two cells may share a key (a hash): their records then share a list, which the distance
// test sorts out. The key is mixed axis by axis, so cells of one x (and y) share a
// prefix.
std::uint64_t level_key(int level) {
  return mix(static_cast<std::uint64_t>(level - kMinLevel) + 1);
}
std::uint64_t then(std::uint64_t key, std::int64_t v) {
  return mix(key ^ static_cast<std::uint64_t>(v));
}
std::uint64_t cell_key(int level, std::int64_t x, std::int64_t y, std::int64_t z) {
  return then(then(then(level_key(level), x), y), z);
}

bool cell_index(double v, double inv_cell, std::int64_t& out) {
  const double c = std::floor(v * inv_cell);
  if (!(std::abs(c) < kMaxCell)) return false;  // also NaN
  out = static_cast<std::int64_t>(c);
  return true;
}

bool finite(const V3f& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Open addressing at a load between a third and two thirds.
std::size_t table_size(std::size_t cells) {
  return std::bit_ceil(std::max<std::size_t>(cells + cells / 2, 16));
}
// The occupancy bits: eight per table slot (at most one in twelve set), in words.
std::size_t occupancy_words(std::size_t slots) { return slots / 8; }
// A key's bit: from its high half, which the slot (its low bits) does not use.
std::size_t occupancy_bit(std::uint64_t key, std::size_t bits) {
  return static_cast<std::size_t>(key >> 32) & (bits - 1);
}

}  // namespace

KeyframeReflections::KeyframeReflections(SecondaryHits hits) {
  // Each kept record's cell key beside its place, then sorted by key (ties by place:
  // deterministic).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
  order.reserve(hits.size());
  std::size_t kept = 0;
  for (const SecondaryHit& h : hits) {
    if (!(h.footprint > 0.0f) || !std::isfinite(h.footprint) || !finite(h.position) ||
        !finite(h.shading()))
      continue;
    const int level = level_of(h.footprint);
    const double inv = std::ldexp(1.0, -level);
    std::int64_t x = 0, y = 0, z = 0;
    if (!cell_index(h.position.x, inv, x) || !cell_index(h.position.y, inv, y) ||
        !cell_index(h.position.z, inv, z))
      continue;
    order.emplace_back(cell_key(level, x, y, z), static_cast<std::uint32_t>(kept));
    hits[kept++] = h;
    levels_ |= std::uint64_t{1} << (level + 32);
  }
  hits.resize(kept);
  std::sort(order.begin(), order.end());
  // The records into that order in place, cycle by cycle (a record moves once).
  for (std::size_t i = 0; i < kept; ++i) {
    if (order[i].second == i) continue;
    const SecondaryHit first = hits[i];
    std::size_t j = i;
    for (;;) {
      const std::size_t from = order[j].second;
      order[j].second = static_cast<std::uint32_t>(j);
      if (from == i) {
        hits[j] = first;
        break;
      }
      hits[j] = hits[from];
      j = from;
    }
  }
  hits.shrink_to_fit();
  hits_ = std::move(hits);
  std::size_t cells = 0;
  for (std::size_t i = 0; i < kept; ++i)
    cells += i == 0 || order[i].first != order[i - 1].first;
  table_.assign(table_size(cells), Cell{});
  occupancy_.assign(occupancy_words(table_.size()), 0);
  const std::size_t mask = table_.size() - 1, bits = occupancy_.size() * 64;
  for (std::size_t i = 0; i < kept;) {
    const std::uint64_t key = order[i].first;
    std::size_t j = i + 1;
    while (j < kept && order[j].first == key) ++j;
    std::size_t slot = static_cast<std::size_t>(key) & mask;
    while (table_[slot].end != 0) slot = (slot + 1) & mask;
    table_[slot] = {key, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)};
    const std::size_t bit = occupancy_bit(key, bits);
    occupancy_[bit / 64] |= std::uint64_t{1} << (bit % 64);
    i = j;
  }
}

bool KeyframeReflections::may_hold(std::uint64_t key) const {
  const std::size_t bit = occupancy_bit(key, occupancy_.size() * 64);
  return occupancy_[bit / 64] >> (bit % 64) & 1;
}

const KeyframeReflections::Cell* KeyframeReflections::find(std::uint64_t key) const {
  if (!may_hold(key)) return nullptr;
  const std::size_t mask = table_.size() - 1;
  for (std::size_t slot = static_cast<std::size_t>(key) & mask;;
       slot = (slot + 1) & mask) {
    const Cell& c = table_[slot];
    if (c.end == 0) return nullptr;
    if (c.key == key) return &c;
  }
}

namespace {
// The levels a point of this footprint searches (0: unknown, every level).
void level_span(float footprint, int& first, int& last) {
  const bool known = footprint > 0.0f && std::isfinite(footprint);
  const int own = known ? level_of(footprint) : 0;
  first = known ? std::max(own - 1, kMinLevel) : kMinLevel;
  last = known ? std::min(own + 1, kMaxLevel) : kMaxLevel;
}
}  // namespace

void KeyframeReflections::cells_for_levels(const V3f& p, int first, int last,
                                           Cells& cells) {
  cells.first = first;
  cells.levels = std::min(last - first + 1, Cells::kLevels);
  for (int i = 0; i < cells.levels; ++i) {
    const int level = first + i;
    const double inv = std::ldexp(1.0, -level);
    // The two cells along each axis that hold every point within half a cell of p.
    std::int64_t base[3];
    const float at[3] = {p.x, p.y, p.z};
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside = inside && cell_index(static_cast<double>(at[a]) - std::ldexp(0.5, level),
                                    inv, base[a]);
    cells.inside[i] = inside;
    if (!inside) continue;
    // The eight cells' keys from their shared prefixes (14 mixes, not 32), in the order
    // the records are summed: z, then y, then x.
    const std::uint64_t lk = level_key(level);
    std::uint64_t kxy[2][2];
    for (int dx = 0; dx < 2; ++dx) {
      const std::uint64_t kx = then(lk, base[0] + dx);
      for (int dy = 0; dy < 2; ++dy) kxy[dy][dx] = then(kx, base[1] + dy);
    }
    std::uint64_t* keys = cells.keys[i];
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) *keys++ = then(kxy[dy][dx], base[2] + dz);
  }
}

bool KeyframeReflections::cells_around(const V3f& p, float footprint, Cells& cells) {
  if (!finite(p)) return false;
  int first = 0, last = 0;
  level_span(footprint, first, last);
  if (last - first + 1 > Cells::kLevels) return false;  // unknown: every level
  cells_for_levels(p, first, last, cells);
  return true;
}

bool KeyframeReflections::occupied(const Cells& cells, int i) const {
  return cells.inside[i] && (levels_ >> (cells.first + i + 32) & 1);
}

void KeyframeReflections::prefetch(const Cells& cells) const {
  if (hits_.empty()) return;
  const std::size_t mask = table_.size() - 1;
  for (int i = 0; i < cells.levels; ++i)
    if (occupied(cells, i))
      for (std::uint64_t key : cells.keys[i])
        if (may_hold(key))
          __builtin_prefetch(&table_[static_cast<std::size_t>(key) & mask]);
}

void KeyframeReflections::gather(std::uint32_t id, const Cells& cells, const V3f& p,
                                 const V3f& n, Gathered& g) const {
  // Every cell's table slot fetched together, then the records of the cells found
  // fetched together, then summed in the order of the levels and cells: one probe after
  // another, each a cache miss in a table of a keyframe's records, was most of the time.
  // Of the 23 cells a point asks on average, 2.5 hold records (the atrium's frames
  // 50-69 at 640x480): the occupancy bits, a small array that stays in the cache, keep
  // most of the others from reaching the table.
  prefetch(cells);
  const Cell* found[Cells::kLevels * 8];
  int count = 0;
  for (int i = 0; i < cells.levels; ++i)
    if (occupied(cells, i))
      for (std::uint64_t key : cells.keys[i])
        if (const Cell* c = find(key)) {
          __builtin_prefetch(&hits_[c->begin]);
          found[count++] = c;
        }
  for (int k = 0; k < count; ++k)
    for (std::uint32_t r = found[k]->begin; r < found[k]->end; ++r) {
      const SecondaryHit& h = hits_[r];
      if (h.id != id) continue;
      const V3f offset = h.position - p;
      // Far records out before their normal is decoded (the exact test follows; the
      // margin keeps a record at the footprint's rounding edge for it).
      if (!(offset.length2() <= 1.0001f * h.footprint * h.footprint)) continue;
      if (!(h.normal().dot(n) >= kMinNormalCosine)) continue;
      const float d = offset.length();
      if (!(d < h.footprint)) continue;
      const float w = 1.0f - d / h.footprint;
      const V3f value = h.shading();
      g.sum += value * w;
      g.weight += w;
      const float level_sum = value.x + value.y + value.z;
      g.lo = std::min(g.lo, level_sum);
      g.hi = std::max(g.hi, level_sum);
      ++g.count;
    }
}

bool KeyframeReflections::resolve(const Gathered& g, V3f& shading) {
  // One record cannot tell a smooth light from an edge; records that disagree lie
  // across one.
  if (g.count < kMinRecords || !(g.weight > 0.0f) || g.hi - g.lo > kMaxRange * g.hi)
    return false;
  shading = g.sum / g.weight;
  return true;
}

bool KeyframeReflections::sample(std::uint32_t id, const Cells& cells, const V3f& p,
                                 const V3f& n, V3f& shading) const {
  if (hits_.empty() || !finite(p) || !finite(n)) return false;
  Gathered g;
  gather(id, cells, p, n, g);
  return resolve(g, shading);
}

bool KeyframeReflections::sample(std::uint32_t id, const V3f& p, const V3f& n,
                                 float footprint, V3f& shading) const {
  if (hits_.empty() || !finite(p) || !finite(n)) return false;
  int first = 0, last = 0;
  level_span(footprint, first, last);
  Gathered g;
  Cells cells;
  for (int group = first; group <= last; group += Cells::kLevels) {
    cells_for_levels(p, group, last, cells);
    gather(id, cells, p, n, g);
  }
  return resolve(g, shading);
}

std::size_t KeyframeReflections::bytes() const {
  return hits_.capacity() * sizeof(SecondaryHit) + table_.capacity() * sizeof(Cell) +
         occupancy_.capacity() * sizeof(std::uint64_t);
}

std::size_t KeyframeReflections::bytes_for(std::size_t hits) {
  const std::size_t slots = table_size(hits);
  return hits * sizeof(SecondaryHit) + slots * sizeof(Cell) +
         occupancy_words(slots) * sizeof(std::uint64_t);
}

std::size_t KeyframeReflections::build_bytes(std::size_t hits) {
  return hits * sizeof(std::pair<std::uint64_t, std::uint32_t>);  // keys and places
}

}  // namespace wt
