#pragma once
// The flow section's figures (docs/flow.md): the velocity section through the gate and the wall
// normal stress against height beside Janssen's fitted curve.
#include <optional>
#include <string>

#include "silosense/flow/flow.h"
#include "silosense/report/gnuplot.h"

namespace silosense::report {

// Mean vz on the vertical plane through the axis and the gate of frame `pos` (an index into
// r.frames), as a colour map with the stagnant-zone boundary line.
Figure flow_section_figure(const flow::FlowResult& r, std::size_t pos, const std::string& id);

// Wall normal stress against height of the settled bed (r.frames[settled]) and of a discharge
// frame (r.frames[discharge]), each with its Janssen fit; nullopt without wall contacts.
std::optional<Figure> wall_stress_figure(const flow::FlowResult& r, std::size_t settled,
                                         std::size_t discharge, const std::string& id);

}  // namespace silosense::report
