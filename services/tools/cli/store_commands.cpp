// Commands on a recorded store: export, replay, analyze.
#include <fstream>
#include <iostream>
#include <memory>

#include "analysis/field_analysis.h"
#include "cli/command.h"
#include "cli/dds_flags.h"
#include "cli/parse.h"
#include "core/atomic_file.h"
#include "core/data_dir.h"
#include "core/shutdown.h"
#include "recorder/replay.h"
#include "store/export.h"

namespace bionic::cli {
namespace {

struct ExportArgs {
  std::string store;
  std::string session;
  std::string format = "csv";
  std::string out;
};

Status RunExport(const ExportArgs& a) {
  const std::string path = a.store.empty() ? DefaultStorePath() : a.store;
  auto store = store::SessionStore::Open(path, /*read_only=*/true);
  if (!store.ok()) return store.status();
  if (a.format == "geotiff" || a.format == "cog") {
    auto tiff = store::LatestMapGeoTiff(
        *store, a.session,
        a.format == "cog" ? gis::TiffLayout::kCloudOptimized : gis::TiffLayout::kStripped);
    if (!tiff.ok()) return tiff.status();
    const std::string out = a.out.empty() ? tiff->name : a.out;
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically(out, tiff->bytes));
    std::cout << out << "\n";
    return Status::Ok();
  }
  if (a.format == "raster" || a.format == "asc") {
    const std::string base = a.out.empty() ? a.session + "_map" : a.out;
    auto files = store::WriteLatestMapRaster(
        *store, a.session, base,
        a.format == "asc" ? store::MapFiles::kAsciiGrids : store::MapFiles::kAll);
    if (!files.ok()) return files.status();
    for (const std::string& f : *files) std::cout << f << "\n";
    return Status::Ok();
  }
  if (a.format == "gpkg") {
    if (a.out.empty() || a.out == "-") {
      return Status::InvalidArgument("--format gpkg needs --out FILE.gpkg (a binary file)");
    }
    auto gpkg = store::ReadingsGeoPackage(*store, a.session);
    if (!gpkg.ok()) return gpkg.status();
    BIONIC_RETURN_IF_ERROR(WriteFileAtomically(a.out, *gpkg));
    std::cout << a.out << "\n";
    return Status::Ok();
  }
  StatusOr<std::string> text =
      a.format == "csv"       ? store::ReadingsCsv(*store, a.session)
      : a.format == "geojson" ? store::ReadingsGeoJson(*store, a.session)
                              : StatusOr<std::string>(Status::InvalidArgument(
                                    "--format must be csv, geojson, gpkg, geotiff, cog, asc or "
                                    "raster"));
  if (!text.ok()) return text.status();
  if (a.out.empty() || a.out == "-") {
    std::cout << *text;
    return Status::Ok();
  }
  return WriteFileAtomically(a.out, *text);
}

}  // namespace

void RegisterStoreCommands(CLI::App& app, CommandContext& context) {
  {
    auto args = std::make_shared<ExportArgs>();
    CLI::App* sub = app.add_subcommand(
        "export", "A recorded session's readings (CSV, GeoJSON, GeoPackage) or latest map");
    sub->add_option("--session", args->session, "Session id")->required();
    sub->add_option("--format", args->format,
                    "Readings: csv, geojson (RFC 7946, WGS84) or gpkg (a GeoPackage point layer "
                    "in the map's CRS). The latest map: geotiff (estimate and standard "
                    "deviation, with its CRS), cog (the same, cloud-optimised), asc (ESRI ASCII "
                    "grids of the estimate and variance, each with its .prj) or raster (asc, a "
                    "PNG, the cells as CSV and the map's metadata)")
        ->capture_default_str();
    sub->add_option("--store", args->store, "SQLite store (default: the data directory)");
    sub->add_option("--out", args->out,
                    "File to write (default: standard output; gpkg needs one; for asc and raster "
                    "the base name, default SESSION_map; for geotiff and cog "
                    "<session name>_<date>_map.tif)");
    sub->callback(
        [args, &context] { context.exit_code = ReportStatus("export", RunExport(*args)); });
  }
  {
    auto flags = std::make_shared<DdsFlags>();
    auto options = std::make_shared<recorder::ReplayOptions>();
    CLI::App* sub = app.add_subcommand(
        "replay", "Republish a recorded session's readings into DDS under a new session id");
    AddDdsFlags(sub, flags.get());
    sub->add_option("--session", options->session_id, "Recorded session")->required();
    sub->add_option("--into", options->into_session,
                    "New session id (default: SESSION-replay-<time>)");
    sub->add_option("--speed", options->speed, "Pace: 1 as recorded, 10 faster, 0 at once")
        ->capture_default_str();
    sub->add_option("--store", options->store_path, "SQLite store (default: the data directory)");
    sub->callback([flags, options, &context] {
      InstallShutdownHandlers();
      if (options->store_path.empty()) options->store_path = DefaultStorePath();
      StatusOr<dds::DdsOptions> dds_options = ResolveDds(*flags, "replay");
      if (!dds_options.ok()) {
        context.exit_code = ReportStatus("replay", dds_options.status());
        return;
      }
      auto participant = dds::Participant::Create(*dds_options);
      if (!participant.ok()) {
        context.exit_code = ReportStatus("replay", participant.status());
        return;
      }
      context.exit_code = ReportStatus(
          "replay", recorder::RunReplay(
                        **participant, *options, [] { return ShutdownRequested(); }, std::cout));
    });
  }
  {
    auto options = std::make_shared<analysis::AnalyzeOptions>();
    auto sessions = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand(
        "analyze", "The paper's field analysis: CA and SSE of sessions against their pooled map");
    sub->add_option("--store", options->store_path, "SQLite store (default: the data directory)");
    sub->add_option("--sessions", *sessions, "Sessions A,B,… (the first one's grid is used)")
        ->required();
    sub->add_option("--out", options->out_dir, "Output folder")->required();
    auto truth = std::make_shared<std::string>("leave-one-out");
    sub->add_option("--truth", *truth,
                    "Each session's ground truth: leave-one-out (kriged from the other sessions) "
                    "or pooled (from all, the session included)")
        ->capture_default_str();
    auto starts = std::make_shared<std::string>();
    sub->add_option("--starts", *starts,
                    "Start strategy of each session for the report: ID=LABEL,… (e.g. "
                    "a=centre,b=edges)");
    sub->add_option("--map-after", options->map_after,
                    "Write each session's map after this many readings")
        ->capture_default_str();
    sub->callback([options, sessions, truth, starts, &context] {
      if (*truth != "leave-one-out" && *truth != "pooled") {
        context.exit_code = ReportStatus(
            "analyze", Status::InvalidArgument("--truth must be leave-one-out or pooled"));
        return;
      }
      options->leave_one_out = *truth == "leave-one-out";
      options->starts.clear();
      if (!starts->empty()) {
        StatusOr<std::vector<std::string>> pairs = ParseNameList(*starts, "--starts");
        if (!pairs.ok()) {
          context.exit_code = ReportStatus("analyze", pairs.status());
          return;
        }
        for (const std::string& pair : *pairs) {
          const size_t eq = pair.find('=');
          if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size()) {
            context.exit_code = ReportStatus(
                "analyze",
                Status::InvalidArgument("--starts takes ID=LABEL pairs, not '" + pair + "'"));
            return;
          }
          options->starts.emplace_back(pair.substr(0, eq), pair.substr(eq + 1));
        }
      }
      if (options->map_after < 1) {
        context.exit_code =
            ReportStatus("analyze", Status::InvalidArgument("--map-after must be at least 1"));
        return;
      }
      if (options->store_path.empty()) options->store_path = DefaultStorePath();
      StatusOr<std::vector<std::string>> list = ParseNameList(*sessions, "--sessions");
      if (!list.ok()) {
        context.exit_code = ReportStatus("analyze", list.status());
        return;
      }
      options->sessions = *list;
      context.exit_code = ReportStatus("analyze", analysis::RunFieldAnalysis(*options, std::cout));
    });
  }
}

}  // namespace bionic::cli
