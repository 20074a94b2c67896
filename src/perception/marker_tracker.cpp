#include "reemvs/perception/marker_tracker.hpp"

namespace reemvs {

MarkerObservation MarkerTrack::update(const MarkerObservation& ob, double now) {
  if (ob.detected) {
    last_ = ob;
    ever_ = true;
    return ob;
  }
  MarkerObservation out = ever_ ? last_ : ob;
  out.detected = false;
  out.status = (ever_ && now - last_.stamp <= hold_) ? MarkerStatus::Held : MarkerStatus::Lost;
  return out;
}

Observations MarkerTracker::update(const Observations* fresh, double now) {
  const MarkerObservation none;
  Observations out;
  out.hand = hand_.update(fresh ? fresh->hand : none, now);
  out.object = object_.update(fresh ? fresh->object : none, now);
  return out;
}

}  // namespace reemvs
