// The strategy a SessionConfig or GoalAssignment carries. Messages name it in their `strategy`
// string; a message stored before strategies had names has an empty string and its strategy in
// the legacy enum (idl/dds/Common.idl), which these read and write so that nobody else has to.
#pragma once

#include <string>

#include "dds/topics.h"

namespace bionic::dds {

std::string StrategyOf(const msg::SessionConfig& config);
std::string StrategyOf(const msg::GoalAssignment& goal);

// Sets the name and the legacy field that goes with it.
void SetStrategy(const std::string& name, msg::SessionConfig* config);
void SetStrategy(const std::string& name, msg::GoalAssignment* goal);

}  // namespace bionic::dds
