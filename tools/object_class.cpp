#include "tools/object_class.h"

namespace cellwatch::tools {

const char* to_string(ObjectClass c) {
  switch (c) {
    case ObjectClass::true_object: return "object";
    case ObjectClass::pseudo: return "pseudo";
    case ObjectClass::robot_adjacent: return "robot_adjacent";
    case ObjectClass::robot_piece: return "robot_piece";
    case ObjectClass::unknown: return "unknown";
  }
  return "unknown";
}

void classify_objects(const CycleReport& r, std::span<const GroundTruth::Kind> kinds, std::vector<ObjectClass>& out) {
  out.resize(r.fused_objects.size());
  for (size_t j = 0; j < out.size(); ++j) {
    if (j < r.robot_piece.size() && r.robot_piece[j]) {
      out[j] = ObjectClass::robot_piece;  // explained by the known volumes, whatever it holds
    } else if (j >= kinds.size()) {
      out[j] = ObjectClass::unknown;
    } else {
      out[j] = kinds[j] == GroundTruth::Kind::object   ? ObjectClass::true_object
               : kinds[j] == GroundTruth::Kind::pseudo ? ObjectClass::pseudo
                                                       : ObjectClass::robot_adjacent;
    }
  }
}

ObjectCounts count_objects(std::span<const ObjectClass> classes) {
  ObjectCounts n;
  for (const ObjectClass c : classes) {
    switch (c) {
      case ObjectClass::true_object: ++n.true_objects; break;
      case ObjectClass::pseudo: ++n.pseudo; break;
      case ObjectClass::robot_adjacent: ++n.robot_adjacent; break;
      case ObjectClass::robot_piece: ++n.robot_pieces; break;
      case ObjectClass::unknown: ++n.unknown; break;
    }
  }
  return n;
}

}  // namespace cellwatch::tools
