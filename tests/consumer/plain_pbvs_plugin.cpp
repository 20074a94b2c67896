// The user's control law as a plugin of the reemvs executable:
//   reemvs run SCENARIO.yaml --controller libplain_pbvs.so
//   reemvs sweep CAMPAIGN.yaml --controller libplain_pbvs.so
// Built with find_package(reemvs) against reemvs::plugin (headers only).
#include <reemvs/control/controller_plugin.hpp>

#include "plain_pbvs.hpp"

REEMVS_CONTROLLER_PLUGIN(consumer::PlainPbvs, "plain_pbvs")
