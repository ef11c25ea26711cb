#pragma once
/// The simulator as a frame source of the main job. It lives in eval, not in pipeline, so that
/// linking the master and the camera nodes does not link the simulator.

#include "percept/pipeline/Pipeline.hpp"
#include "percept/sim/Simulator.hpp"

namespace percept::eval {

/// Frames rendered on the camera workers, with ground truth.
class SimSource final : public pipeline::FrameSource {
public:
    explicit SimSource(sim::Simulator& sim) : sim_(sim) {}
    const NetworkInfo& network() const override { return sim_.network(); }
    std::optional<Ticket> Next() override;
    void Load(Ticket& ticket, pipeline::SourceFrame& out) const override;
    std::size_t FrameCount() const override { return sim_.FrameCount(); }

private:
    sim::Simulator& sim_;
};

}  // namespace percept::eval
