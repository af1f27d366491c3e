// The run's shape from what it writes: EXR frames with their pixel flow need a rendered
// neighbour on each side and the flow's buffers; colour-only EXR, like PNG, needs neither.
#include "engine/run/run_memory.hpp"

#include <gtest/gtest.h>

namespace wt {
namespace {

RunShape shape_of(bool exr, bool flow, bool png) {
  RenderShapeInputs in;
  in.mode = RenderMode::Trace;
  in.width = 64;
  in.height = 48;
  in.exr = exr;
  in.flow = flow;
  in.png = png;
  return render_shape(in);
}

TEST(RunMemory, OnlyExrWithItsFlowRendersNeighboursAndHoldsTheFlow) {
  const RunShape all = shape_of(true, true, false);
  const RunShape color = shape_of(true, false, false);
  const RunShape png = shape_of(false, false, true);
  EXPECT_EQ(all.halo, 1);
  EXPECT_EQ(color.halo, 0);
  EXPECT_EQ(png.halo, 0);
  EXPECT_GT(all.writer_bytes, color.writer_bytes);
  EXPECT_GT(color.writer_bytes, 0);
  EXPECT_GT(all.output_bytes, color.output_bytes);
  // The flow asked of a PNG run changes nothing: it has no EXR to carry it.
  EXPECT_EQ(shape_of(false, true, true).halo, 0);
  EXPECT_EQ(writer_bytes(64, 48, false, true, true, false),
            writer_bytes(64, 48, false, false, true, false));
}

}  // namespace
}  // namespace wt
