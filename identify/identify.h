/*
 * identify/identify.h - the measurement side, one include for all of it:
 * from a recording in SI to the verdict (DESIGN.md section 4).
 *
 *   identify/layout.h           sensor layout -> observable rigid-body motions
 *   identify/motion.h           recording -> axle motion; the motion file
 *   identify/characteristics.h  motion -> characteristics, events, verdict
 *   identify/landing.h          touchdown, lift-off, wheel spin-up
 *   identify/analysis.h         the whole identification in one call
 *   identify/plausible.h        plausibility checks, roll bound, axis sensitivity
 * The tyre physics they use lives in model/ (model/tyre.h,
 * model/tyre_params.h, model/tyre_load.h).
 *
 * Ownership: structs documented "caller-owned" use _init/_release; returned
 * arrays inside them are owned by the struct. Functions taking
 * `char *err, size_t errlen` fill err on failure (common/common.h).
 */
#ifndef SHIMMY_IDENTIFY_H
#define SHIMMY_IDENTIFY_H

#include "identify/analysis.h"
#include "identify/characteristics.h"
#include "identify/landing.h"
#include "identify/layout.h"
#include "identify/motion.h"
#include "identify/plausible.h"
#include "model/tyre.h"
#include "model/tyre_load.h"
#include "model/tyre_params.h"

#endif /* SHIMMY_IDENTIFY_H */
