// The evaluation protocol of `percept fall eval` in the library: a small split end to end, its
// report, and the overlap check.
#include "percept/eval/FallExperiment.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept::test {
namespace {

TEST(FallExperiment, ASmallSplitTrainsTestsAndReports) {
    eval::FallSplitConfig c;
    c.scenes = 4;
    c.test_scenes = 2;
    c.training.patch_svm.grid_search = c.training.cluster_svm.grid_search = false;
    int in_place = 0, lines = 0;
    const auto r = eval::RunFallSplit(c, [&](const std::string&, bool place) { (place ? in_place : lines)++; });
    EXPECT_GT(in_place, 0);  // frames generated
    EXPECT_GT(lines, 0);     // training
    EXPECT_GT(r.scores.frames, 0u);
    EXPECT_GT(r.scores.lying_seen, 0u);
    // Each seen lying person is a TP or a FN of the single view; the map only removes accepted ones.
    EXPECT_EQ(r.scores.single_view.tp + r.scores.single_view.fn, r.scores.lying_seen);
    EXPECT_LE(r.scores.single_view_map.tp, r.scores.single_view.tp);
    ASSERT_TRUE(r.models.patch && r.models.cluster);
    const std::string md = eval::FallSplitMarkdown(1, c, r);
    EXPECT_NE(md.find("## Split 1: trained on `open` (seeds 1..4) and `negatives` (seeds 1..2), tested on "
                      "`cluttered` (seeds 1001..1002)"),
              std::string::npos)
        << md;
    EXPECT_NE(md.find("| SV + map verification |"), std::string::npos);
    const std::string mean = eval::FallMeanMarkdown({r.scores, r.scores});
    EXPECT_NE(mean.find("| stage | split 1 | split 2 | mean |"), std::string::npos) << mean;

    c.test_seed = 3;  // inside the training seeds 1..4
    EXPECT_ERROR_CONTAINS(eval::RunFallSplit(c), "test scenes 3..4 overlap the training scenes 1..4");
}

}  // namespace
}  // namespace percept::test
