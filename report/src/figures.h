#pragma once
// The report's figures as gnuplot scripts over data computed from ReportData. Each builder
// returns a Figure (script + data + caption); render_figure draws it.
#include <optional>
#include <vector>

#include "report_data.h"
#include "silosense/report/gnuplot.h"

namespace silosense::report {

// Mass inside vs time with the Beverloo line; nullopt for a surface file (no history).
std::optional<Figure> discharge_figure(const ReportData& d, const ScenarioData& s,
                                       std::size_t index);
// Top-view height maps of up to `max_maps` snapshots with the wall, the gate and the layouts.
Figure height_map_figure(const ReportData& d, const ScenarioData& s, std::size_t index,
                         int max_maps);
// Bed height along the diameter through the gate, one curve per snapshot.
Figure section_figure(const ReportData& d, const ScenarioData& s, std::size_t index,
                      int max_curves);
// Reference volume and each table layout's estimate over time.
Figure volume_figure(const ReportData& d, const ScenarioData& s, std::size_t index);
// The objective's error against the number of sensors: optimal, rules of thumb, random spread.
Figure sensor_count_figure(const ReportData& d);
// Histograms of the error of random layouts, one panel per sensor count.
std::optional<Figure> random_figure(const ReportData& d);
// Training, held-out and this report's errors of the layouts of layouts.json.
std::optional<Figure> train_test_figure(const ReportData& d);

// The layouts drawn on maps and compared over time: the thesis set and the optimal ones.
std::vector<const LayoutResult*> table_layouts(const ReportData& d);

}  // namespace silosense::report
