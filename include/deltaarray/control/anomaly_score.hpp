#pragma once
/// @file
/// Which deltas behave unlike their commands, from the object's response alone (issue 14:
/// unknown faults are detectable). The fault diagnosis, one header per job:
/// - delta_anomaly_score.hpp: the per-delta anomaly score (its file comment has the model),
/// - load_shares.hpp: the share of the object's weight each contact carries (the model's
///   weights),
/// - contact_command_recorder.hpp: what the controller commanded each delta in contact,
/// - anomaly_monitor.hpp: the two in a closed loop, from measured or estimated poses,
/// - top_k_hits.hpp: how often the true faulty deltas rank first.
/// Included on its own, not by control.hpp (docs/design.md "Layers").

#include "deltaarray/control/anomaly_monitor.hpp"
#include "deltaarray/control/contact_command_recorder.hpp"
#include "deltaarray/control/delta_anomaly_score.hpp"
#include "deltaarray/control/load_shares.hpp"
#include "deltaarray/control/top_k_hits.hpp"
