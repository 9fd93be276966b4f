#pragma once
// The key tables of the config sections the solvers own (core/ConfigFields.h): volume, contact.
#include "core/ConfigFields.h"

namespace softpath::solvers {

const core::FieldTable<core::VolumeConfig>& volumeFields();
const core::FieldTable<core::ContactConfig>& contactFields();

}  // namespace softpath::solvers
