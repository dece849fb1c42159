#pragma once
// Figures are drawn by gnuplot (Debian package gnuplot-nox, terminal pngcairo): each figure is a
// script and its data files under DIR/plots/, kept beside the PNG so anyone can restyle a plot
// and rerun `gnuplot NAME.gp` without silosense.
#include <string>
#include <utility>
#include <vector>

namespace silosense::report {

struct Figure {
  std::string id;       // file stem: plots/<id>.png, .gp and <id>*.dat
  std::string caption;  // what is plotted, units, how to read it
  int width_px = 1000;
  int height_px = 600;
  // Data files as (file name inside plots/, content).
  std::vector<std::pair<std::string, std::string>> data;
  // The plotting commands; terminal and output are prepended by render_figure.
  std::string script;
};

// The gnuplot executable: $SILOSENSE_GNUPLOT if set, else `gnuplot` on PATH. Throws
// io::RuntimeFailure naming the Debian package gnuplot-nox when it is missing.
std::string find_gnuplot();

// Writes the data and script into `plots_dir`, runs gnuplot on it and checks that it exited 0 and
// wrote a non-empty PNG. Returns the PNG's path. Throws io::RuntimeFailure with gnuplot's
// messages otherwise.
std::string render_figure(const std::string& gnuplot, const std::string& plots_dir,
                          const Figure& figure);

// A gnuplot single-quoted string literal ('' stands for a quote inside).
std::string gp_quote(const std::string& s);

// The common look: fonts, grid, border, a colour-blind-safe line palette (Okabe-Ito).
std::string gp_style();

}  // namespace silosense::report
