// SPDX-License-Identifier: MIT
// Umbrella header of the Vorton library.
#pragma once

#include "vorton/body.h"
#include "vorton/distributions.h"
#include "vorton/emitter.h"
#include "vorton/math.h"
#include "vorton/settings.h"
#include "vorton/simulation.h"
#include "vorton/snapshot.h"
#include "vorton/span.h"
#include "vorton/status.h"
#include "vorton/version.h"
