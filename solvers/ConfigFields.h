#pragma once
// The key tables of the config sections the solvers own (core/ConfigFields.h): volume, contact,
// contact.friction.
#include "core/ConfigFields.h"

namespace softpath::solvers {

const core::FieldTable<core::VolumeConfig>& volumeFields();
const core::FieldTable<core::ContactConfig>& contactFields();
const core::FieldTable<core::FrictionConfig>& frictionFields();

}  // namespace softpath::solvers
