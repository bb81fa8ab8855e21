#pragma once
// Small ImGui helpers shared by the panels: two-column "label: value" tables, the message colours, number
// formatting and the text of a running solve.

#include "spin/jobs/solver_worker.h"

#include <imgui.h>
#include <string>
#include <vector>

namespace spin::app {

inline const ImVec4 kErrorColor(1.0f, 0.42f, 0.38f, 1.0f);
inline const ImVec4 kWarningColor(1.0f, 0.8f, 0.35f, 1.0f);
inline const ImVec4 kOkColor(0.55f, 0.9f, 0.55f, 1.0f);

/// printf of one number ("%.3g") into a string.
std::string format(const char* fmt, double value);
/// "solving... 0.4 s, 5 solves, residual 3.2e-07" for the status line.
std::string progressText(const SolveProgress& progress);

/// A two-column table; the label column is labelWidth wide (0: 8.5 font sizes). End it with ImGui::EndTable().
bool beginTable(const char* id, float labelWidth = 0);
/// One "label: value" row of such a table.
void row(const char* label, const std::string& value);
void row(const char* label, int value);

/// A tooltip for the last item when it is hovered.
void tooltip(const char* text);
/// Greyed explanatory text that wraps at the panel's width instead of being clipped.
void hint(const std::string& text);
/// Text that wraps at the panel's width.
void wrapped(const std::string& text);

/// A line plot of values[0..n) against their index, with axes: the y range labelled at its ends (yName beside
/// the top), the first and last index under the x axis (xName between them), a dot on each value.
void plotWithAxes(const char* id, const std::vector<double>& values, const char* yName, const char* xName,
                  float height);

} // namespace spin::app
