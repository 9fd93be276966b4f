#pragma once
// The key table of the config's top level, which experiments owns (core/ConfigFields.h): the
// experiment's name and seed. The sections below it have tables of their own in their layers.
#include "core/ConfigFields.h"

namespace softpath::experiments {

const core::FieldTable<core::ExperimentConfig>& topLevelFields();

}  // namespace softpath::experiments
