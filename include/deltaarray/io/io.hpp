#pragma once
/// @file
/// Umbrella header of the io module: SVG figures and charts, CSV and Markdown tables, JSON
/// summaries and records, rollout replay pages (not part of deltaarray.hpp: include it where you
/// write files).

#include "deltaarray/io/array_figure.hpp"
#include "deltaarray/io/csv.hpp"
#include "deltaarray/io/json.hpp"
#include "deltaarray/io/markdown.hpp"
#include "deltaarray/io/plot.hpp"
#include "deltaarray/io/record_json.hpp"
#include "deltaarray/io/replay.hpp"
#include "deltaarray/io/rollout_figure.hpp"
#include "deltaarray/io/svg.hpp"
#include "deltaarray/io/svg_writer.hpp"
#include "deltaarray/io/text_file.hpp"
