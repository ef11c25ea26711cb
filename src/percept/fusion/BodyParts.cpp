#include "percept/fusion/BodyParts.hpp"

namespace percept::fusion {

std::string_view PartName(int label) {
    if (label == 0) return "background";
    return label > 0 && label < kNumLabels ? BodyPartName(static_cast<Part>(label)) : "?";
}

}  // namespace percept::fusion
