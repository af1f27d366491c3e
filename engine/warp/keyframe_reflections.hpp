#pragma once
// The shading of the diffuse points a keyframe saw in its mirrors and through its glass:
// the secondary hits its trace shaded (Tracer::trace), kept for its derived frames. A
// mirror shows what is behind the camera, which no keyframe's own pixels hold (of the
// diffuse hits of a derived frame's mirror rays on the atrium, a few percent lie on a
// keyframe's pixels), while the keyframe's own mirror showed nearly the same points.
//
// A point is shaded from the records on its object, with a normal on its side, that lie
// within their own footprint of it, each weighed by how near it is (a tent over its
// footprint). A footprint is about the spacing of the neighbouring pixels' rays there, so
// a point between a keyframe's records has some within reach; a point the keyframe did
// not see through its mirrors has none, and is shaded by the tracer. So is a point whose
// records disagree (a shadow's edge, where a mean is wrong on either side) or that has
// only one (which cannot tell). On the atrium (frame 104 between keyframes 100 and 108,
// 640x480) the mirror's pixels then differ from the ones shaded hit by hit by 0.35 % on
// average, 99 % of them by less than 6.8 % (without the two rules, with the longer
// footprint step and a normal within 0.95: 0.63 % and 10 %, a few pixels by 180 %), for
// 91 % of their diffuse hits taken from the keyframes; at 320x240 0.35 %, 5.2 % and 69 %.
// The hits shaded one by one are not the reference either: their 16 light samples a point
// leave a penumbra's noise that the records' mean smooths.
//
// The records are found through a grid per footprint size (a record of footprint f lies
// in the level whose cells are at least 2f wide), hashed: a point looks in the 2 x 2 x 2
// cells around it on the levels of its own footprint and the two beside it.
#include "engine/trace/shading_lookup.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace wt {

class KeyframeReflections {
 public:
  // The records of one keyframe's trace; those that are not finite are left out.
  explicit KeyframeReflections(SecondaryHits hits);

  // The shading over the albedo at p on object id (unit normal n facing the ray; the
  // ray's footprint there, 0: unknown, every level is searched); false where no record is
  // within reach.
  bool sample(std::uint32_t id, const V3f& p, const V3f& n, float footprint,
              V3f& shading) const;

  // The cells a point searches, whatever the keyframe (their keys do not depend on its
  // records): a caller that samples several keyframes at one point computes them once,
  // and starts fetching every keyframe's (prefetch) before it samples any, so that it
  // waits for their memory once.
  struct Cells {
    static constexpr int kLevels = 3;  // a known footprint's level and the two beside
    int first = 0, levels = 0;
    bool inside[kLevels] = {};
    std::uint64_t keys[kLevels][8] = {};
  };
  // False for a footprint that is not known (0: every level is searched) or a point
  // that is not finite: sample with the footprint instead.
  static bool cells_around(const V3f& p, float footprint, Cells& cells);
  void prefetch(const Cells& cells) const;
  // sample(id, p, n, footprint, shading), bit for bit, for cells_around(p, footprint).
  bool sample(std::uint32_t id, const Cells& cells, const V3f& p, const V3f& n,
              V3f& shading) const;

  std::size_t size() const { return hits_.size(); }
  std::size_t bytes() const;
  // The most bytes a keyframe of at most `hits` records holds, and what the constructor
  // holds besides while it sorts them.
  static std::size_t bytes_for(std::size_t hits);
  static std::size_t build_bytes(std::size_t hits);

  // Records of a cosine below this with the point's normal are on another side.
  // (About 6 degrees: a column's records further round it see other light.)
  static constexpr float kMinNormalCosine = 0.995f;
  // A point takes its records' mean only where there are at least this many and their
  // brightest and darkest (the sum of the three channels) differ by at most this share
  // of the brightest.
  static constexpr int kMinRecords = 2;
  static constexpr float kMaxRange = 0.1f;

 private:
  struct Cell {
    std::uint64_t key = 0;
    std::uint32_t begin = 0, end = 0;  // its records: hits_[begin, end)
  };
  // False: no cell of this key holds records (true: one may).
  bool may_hold(std::uint64_t key) const;
  const Cell* find(std::uint64_t key) const;
  // The records' sums so far, over levels in increasing order.
  struct Gathered {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    int count = 0;
    V3f sum{0, 0, 0};
    float weight = 0;
  };
  // The cells of levels [first, first + Cells::kLevels) within [first, last].
  static void cells_for_levels(const V3f& p, int first, int last, Cells& cells);
  bool occupied(const Cells& cells, int level_index) const;
  void gather(std::uint32_t id, const Cells& cells, const V3f& p, const V3f& n,
              Gathered& g) const;
  static bool resolve(const Gathered& g, V3f& shading);

  SecondaryHits hits_;       // sorted by their cells' keys
  std::vector<Cell> table_;  // open addressing, a power of two long; end == 0: empty
  std::vector<std::uint64_t> occupancy_;  // bit occupancy_bit(key): a cell of key is in
  std::uint64_t levels_ = 0;              // bit L + 32: some record lies on level L
};

}  // namespace wt
