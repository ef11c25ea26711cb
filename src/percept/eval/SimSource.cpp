#include "percept/eval/SimSource.hpp"

namespace percept::eval {

std::optional<pipeline::FrameSource::Ticket> SimSource::Next() {
    const auto c = sim_.NextCapture();
    if (!c) return std::nullopt;
    return Ticket{c->camera, c->index, c->t_s, 0, std::nullopt};
}

void SimSource::Load(Ticket& ticket, pipeline::SourceFrame& out) const {
    thread_local sim::SimFrame buffer;  // image buffers reused frame after frame
    sim_.RenderInto(ticket.camera, ticket.index, ticket.t_s, buffer);
    out.frame = buffer.frame;
    out.truth = buffer.truth;
}

}  // namespace percept::eval
