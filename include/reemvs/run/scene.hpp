#pragma once
// The scenario's scene against the model's: the distractors in their slots,
// the materials' colours (appearance) and the lights (lighting.turn_deg,
// lighting.count).  The true world only: the controllers' nominal model
// knows nothing of them.
#include <string>
#include <vector>

#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/world.hpp"

namespace reemvs {

// The model's slot bodies for distractors: distractor_1, distractor_2, ...
// (mocap bodies with geoms distractor_<k>_shape and distractor_<k>_plate).
int distractorSlots(const mjModel& m);
// Slot k's body name (k from 0): distractor_<k + 1>.
std::string distractorSlotName(int k);

// Throws InputError (Scenario::errorAt: file, key and line) where the model
// cannot show what the scenario asks: more distractors than slots, a marker id
// without its material aruco_<id>, a colour for a material the model lacks.
void checkSceneAgainstModel(const Scenario& s, const mjModel& m);

// Edits a copy of the compiled model (trueWorldModel): each distractor's
// slot given its shape, size, colour and marker plate and put in a drawn
// group; the colours; the lights turned and counted.  A scenario that sets
// none of these leaves the model as it was.
void dressScene(mjModel& m, const Scenario& s);

// When and where each distractor is on the table (World::setMocapSchedule).
std::vector<MocapPresence> distractorSchedule(const mjModel& m, const Scenario& s);

}  // namespace reemvs
