// `bionic krige`: Ordinary Kriging of a CSV of points onto a grid, with a fitted or fixed
// variogram. Output columns x,y,estimate,variance, one row per cell centre, ordered by y then x.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/command.h"
#include "cli/parse.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "geostat/empirical_variogram.h"
#include "geostat/local_kriging.h"
#include "geostat/ordinary_kriging.h"
#include "geostat/variogram_fit.h"

namespace bionic::cli {
namespace {

struct KrigeArgs {
  std::string points;
  std::string value_column = "value";
  std::string grid;
  double cell = 0.0;
  std::string origin = "0,0";
  std::string model = "spherical";
  std::string variogram;
  std::string weights = "gstat";
  std::string duplicates = "merge";
  std::string out;
  std::string variogram_out;
  // 0: global kriging; otherwise each cell from its nmax nearest locations (within maxdist).
  size_t nmax = 0;
  double maxdist = std::numeric_limits<double>::infinity();
};

std::string FormatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// The grid of --grid, --cell and --origin.
StatusOr<GridSpec> KrigeGrid(const KrigeArgs& args) {
  int width = 0, height = 0;
  BIONIC_RETURN_IF_ERROR(ParseGridSize(args.grid, &width, &height));
  double x0 = 0.0, y0 = 0.0;
  BIONIC_RETURN_IF_ERROR(ParsePair(args.origin, "--origin", &x0, &y0));
  GridSpec grid;
  grid.width = width;
  grid.height = height;
  grid.cell_size_m = args.cell;
  grid.origin_x_m = x0;
  grid.origin_y_m = y0;
  std::string error;
  if (!grid.IsValid(&error)) return Status::InvalidArgument(error);
  return grid;
}

// The points of --points: x, y and the value column, at least three.
StatusOr<std::vector<geostat::Reading>> ReadPoints(const KrigeArgs& args) {
  StatusOr<CsvTable> table = ReadCsvFile(args.points);
  if (!table.ok()) return table.status();
  StatusOr<std::vector<double>> xs = table->Numbers("x");
  if (!xs.ok()) return xs.status();
  StatusOr<std::vector<double>> ys = table->Numbers("y");
  if (!ys.ok()) return ys.status();
  StatusOr<std::vector<double>> zs = table->Numbers(args.value_column);
  if (!zs.ok()) return zs.status();
  if (xs->size() < 3) {
    return Status::InvalidArgument(args.points + " has " + std::to_string(xs->size()) +
                                   " points; kriging needs at least 3");
  }

  std::vector<geostat::Reading> readings;
  for (size_t i = 0; i < xs->size(); ++i) readings.push_back({(*xs)[i], (*ys)[i], (*zs)[i]});
  return readings;
}

// The model of --variogram, or one fitted to the points with --model and --weights.
StatusOr<geostat::VariogramFitSummary> KrigeVariogram(
    const KrigeArgs& args, const GridSpec& grid, const std::vector<geostat::Reading>& readings) {
  geostat::VariogramFitSummary fit;
  if (!args.variogram.empty()) {
    StatusOr<geostat::VariogramModel> fixed = geostat::ParseVariogramModel(args.variogram);
    if (!fixed.ok()) return fixed.status();
    fit.model = *fixed;
    fit.fitted = false;
    fit.converged = true;
    fit.message = "fixed by --variogram";
  } else {
    geostat::VariogramFitOptions fit_options;
    StatusOr<geostat::ModelType> type = geostat::ParseModelType(args.model);
    if (!type.ok()) return type.status();
    fit_options.model = *type;
    if (args.weights == "gstat") {
      fit_options.weights = geostat::FitWeights::kGstatDefault;
    } else if (args.weights == "cressie") {
      fit_options.weights = geostat::FitWeights::kCressie;
    } else {
      return Status::InvalidArgument("--weights must be gstat or cressie");
    }
    geostat::EmpiricalVariogram empirical(
        geostat::EmpiricalVariogramOptions::ForDomain(grid.DiagonalM()));
    for (const geostat::Reading& r : readings) empirical.Add(r.x_m, r.y_m, r.value);
    fit = geostat::FitVariogram(empirical, fit_options);
  }

  return fit;
}

// What --variogram-out writes: the model, how it was found, and how the map was kriged.
nlohmann::json VariogramJson(const KrigeArgs& args, const geostat::VariogramFitSummary& fit,
                             size_t points) {
  nlohmann::json v = {{"model", geostat::ModelName(fit.model.type)},
                      {"nugget", fit.model.nugget},
                      {"psill", fit.model.psill},
                      {"range", fit.model.range},
                      {"n_points", points},
                      {"converged", fit.converged},
                      {"fitted", fit.fitted},
                      {"message", fit.message},
                      {"kriging", args.nmax == 0 ? "global" : "local"}};
  if (args.nmax > 0) {
    v["nmax"] = args.nmax;
    if (std::isfinite(args.maxdist)) v["maxdist"] = args.maxdist;
  }
  if (fit.model.type == geostat::ModelType::kMatern ||
      fit.model.type == geostat::ModelType::kStable) {
    v["shape"] = fit.model.shape;
  }
  return v;
}

Status RunKrige(const KrigeArgs& args) {
  StatusOr<GridSpec> made_grid = KrigeGrid(args);
  if (!made_grid.ok()) return made_grid.status();
  const GridSpec grid = *made_grid;
  StatusOr<std::vector<geostat::Reading>> points = ReadPoints(args);
  if (!points.ok()) return points.status();
  const std::vector<geostat::Reading>& readings = *points;

  geostat::KrigingOptions kriging;
  if (args.duplicates == "merge") {
    kriging.duplicates = geostat::DuplicatePolicy::kMerge;
  } else if (args.duplicates == "error") {
    kriging.duplicates = geostat::DuplicatePolicy::kMeasurementError;
  } else {
    return Status::InvalidArgument("--duplicates must be merge or error");
  }

  StatusOr<geostat::VariogramFitSummary> fitted = KrigeVariogram(args, grid, readings);
  if (!fitted.ok()) return fitted.status();
  const geostat::VariogramFitSummary& fit = *fitted;

  const std::vector<double>* estimate = nullptr;
  const std::vector<double>* variance = nullptr;
  std::unique_ptr<geostat::OrdinaryKriging> global;
  std::unique_ptr<geostat::LocalKriging> local;
  if (args.nmax == 0) {
    if (std::isfinite(args.maxdist)) {
      return Status::InvalidArgument("--maxdist needs --nmax (the most locations per cell)");
    }
    auto engine = geostat::OrdinaryKriging::Create(grid, fit.model, readings, kriging);
    if (!engine.ok()) return engine.status();
    global = std::move(*engine);
    estimate = &global->estimate();
    variance = &global->variance();
  } else {
    geostat::NeighbourhoodOptions neighbourhood;
    neighbourhood.nmax = args.nmax;
    neighbourhood.maxdist_m = args.maxdist;
    auto engine = geostat::LocalKriging::Create(grid, fit.model, readings, kriging, neighbourhood);
    if (!engine.ok()) return engine.status();
    local = std::move(*engine);
    estimate = &local->estimate();
    variance = &local->variance();
  }

  std::ostringstream csv;
  csv << "x,y,estimate,variance\n";
  for (size_t g = 0; g < grid.cells(); ++g) {
    csv << FormatNumber(grid.CentreX(grid.ColOf(g))) << ','
        << FormatNumber(grid.CentreY(grid.RowOf(g))) << ',' << FormatNumber((*estimate)[g]) << ','
        << FormatNumber((*variance)[g]) << '\n';
  }
  const nlohmann::json v = VariogramJson(args, fit, readings.size());
  // Both files or neither: nothing is written before everything is computed.
  if (!args.variogram_out.empty()) {
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically(args.variogram_out, v.dump(2) + "\n"));
  }
  if (args.out.empty()) {
    std::cout << csv.str();
  } else {
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically(args.out, csv.str()));
  }
  std::cerr << "bionic krige: " << readings.size() << " points, " << fit.model.ToString()
            << (fit.fitted ? " (fitted)" : " (" + fit.message + ")");
  if (local) {
    std::cerr << ", local kriging from the " << args.nmax << " nearest";
    if (std::isfinite(args.maxdist)) std::cerr << " within " << args.maxdist << " m";
    const size_t empty = local->cells_without_estimate();
    if (empty > 0) std::cerr << "; " << empty << " cells with none within reach (NaN)";
  }
  std::cerr << "\n";
  return Status::Ok();
}

}  // namespace

void RegisterKrigeCommand(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<KrigeArgs>();
  CLI::App* sub = app.add_subcommand(
      "krige", "Ordinary Kriging of CSV points onto a grid (estimate and kriging variance)");
  sub->add_option("--points", args->points, "CSV with a header naming x, y and the value column")
      ->required();
  sub->add_option("--value", args->value_column, "Name of the value column")->capture_default_str();
  sub->add_option("--grid", args->grid, "Grid size in cells, WxH (e.g. 100x100)")->required();
  sub->add_option("--cell", args->cell, "Cell edge, in the points' units (metres)")->required();
  sub->add_option("--origin", args->origin, "South-west corner of the grid, X0,Y0")
      ->capture_default_str();
  sub->add_option("--model", args->model,
                  "Model to fit: spherical, exponential, gaussian, matern, stable")
      ->capture_default_str();
  sub->add_option("--variogram", args->variogram,
                  "Fixed model instead of a fit: MODEL:nugget=A,psill=B,range=C[,shape=K]");
  sub->add_option("--weights", args->weights, "Fit weights: gstat (N/h²) or cressie (N/γ²)")
      ->capture_default_str();
  sub->add_option("--duplicates", args->duplicates,
                  "Readings at one place: merge (mean, exact kriging) or error (nugget as "
                  "measurement error)")
      ->capture_default_str();
  sub->add_option("--nmax", args->nmax,
                  "Moving neighbourhood: krige each cell from its N nearest locations, as "
                  "gstat's nmax (default 0: every location, global kriging)")
      ->check(CLI::Range(size_t{0}, geostat::NeighbourhoodOptions::kMaxNeighbours));
  sub->add_option("--maxdist", args->maxdist,
                  "With --nmax: only locations within D metres, as gstat's maxdist; cells with "
                  "none get NaN")
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", args->out, "Map CSV to write (default: standard output)");
  sub->add_option("--variogram-out", args->variogram_out, "JSON file for the variogram used");
  sub->callback([args, &context] { context.exit_code = ReportStatus("krige", RunKrige(*args)); });
}

}  // namespace bionic::cli
