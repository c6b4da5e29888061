// visionpipe: the command-line front end. Parses the command line (CLI11) and runs one command.
//
// Exit status: 0 success; 1 invalid pipeline, failed run or plugin load errors; 2 bad command line;
// 130 a run stopped by Ctrl-C (SIGINT) or SIGTERM.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <iostream>
#include <map>
#include <system_error>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "cli.hpp"
#include "visionpipe/version.hpp"

namespace {

namespace fs = std::filesystem;
using visionpipe::cli::Format;

// The running binary, so default plugin folders are found wherever it is called from.
fs::path executable_path(const char* argv0) {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return self;
  return fs::absolute(argv0, ec);
}

// Markdown is offered only where it is written (`describe`). The values go into `choices` for the
// completion.
void add_format_option(CLI::App* command, Format& format, visionpipe::cli::CompleteCommand& completion,
                       bool with_markdown = false) {
  static const std::map<std::string, Format> kFormats = {{"text", Format::kText}, {"json", Format::kJson}};
  static const std::map<std::string, Format> kWithMarkdown = {
      {"text", Format::kText}, {"json", Format::kJson}, {"markdown", Format::kMarkdown}};
  const auto& formats = with_markdown ? kWithMarkdown : kFormats;
  CLI::Option* option =
      command
          ->add_option("--format", format, with_markdown ? "output format: text, json or markdown"
                                                         : "output format: text or json")
          ->transform(CLI::CheckedTransformer(formats, CLI::ignore_case))
          ->default_str("text");
  for (const auto& entry : formats) completion.choices[option].push_back(entry.first);
}

void add_file_checks_flag(CLI::App* command, bool& check_input_files) {
  command->add_flag("!--no-file-checks", check_input_files,
                    "do not check that input files exist and globs match (to validate a pipeline for "
                    "another machine)");
}

// A whole number of at least `least`. CLI11's PositiveNumber names its range up to the largest
// double, 300 digits long, in its message.
CLI::Validator count_at_least(long long least) {
  return CLI::Validator(
      [least](std::string& value) -> std::string {
        long long n = 0;
        size_t used = 0;
        try {
          n = std::stoll(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == value.size() && used > 0 && n >= least) return {};
        return "must be a whole number >= " + std::to_string(least) + ", got '" + value + "'";
      },
      "N >= " + std::to_string(least));
}

void add_overrides_option(CLI::App* command, std::vector<std::string>& overrides) {
  command
      ->add_option("--set", overrides,
                   "override a parameter, node.key=value (value as YAML); repeatable, applied last")
      ->type_name("NODE.KEY=VALUE")
      ->allow_extra_args(false);  // one value per --set, so a positional after it stays positional
}

std::string version_text() {
  return std::string("visionpipe ") + visionpipe::kVersion + " (plugin API " +
         std::to_string(visionpipe::kApiVersion) + ")";
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = visionpipe::cli;

  CLI::App app{"visionpipe: vision pipelines as YAML graphs of plugin stages", "visionpipe"};
  app.fallthrough();  // global options are accepted after the command name too
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());

  cli::GlobalOptions global;
  global.executable = executable_path(argv[0]);
  cli::CompleteCommand complete;  // filled as the commands are added (their enumerated options)
  complete.app = &app;
  app.add_option("--plugin-path", global.plugin_paths,
                 "also load plugins from DIR (repeatable; searched after the default folders and "
                 "VISIONPIPE_PLUGIN_PATH)")
      ->type_name("DIR")
      ->allow_extra_args(false);
  app.add_flag("-v,--verbose", global.verbose, "log what the core and the stages do");
  app.add_option_function<std::string>(
         "--var",
         [&global](const std::string& text) {
           const size_t eq = text.find('=');
           const std::string name = text.substr(0, eq);
           const bool name_ok = eq != std::string::npos && !name.empty() &&
                                (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
                                std::all_of(name.begin(), name.end(), [](char c) {
                                  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                                });
           if (!name_ok)
             throw CLI::ValidationError("--var", "expects NAME=VALUE with NAME letters, digits and '_' (e.g. "
                                                 "data=/srv/datasets), got '" + text + "'");
           if (!global.variables.emplace(name, text.substr(eq + 1)).second)
             throw CLI::ValidationError("--var", "'" + name + "' is given twice");
         },
         "set the pipeline variable ${NAME} (repeatable; e.g. data=DIR, the data sets' folder, also "
         "VISIONPIPE_DATA)")
      ->type_name("NAME=VALUE")
      ->trigger_on_parse()
      ->allow_extra_args(false);

  cli::ValidateCommand validate;
  CLI::App* validate_app = app.add_subcommand("validate", "check a pipeline completely, without running it");
  validate_app->add_option("pipeline", validate.pipeline, "pipeline YAML file")->required();
  validate_app->add_option("more", validate.more_pipelines,
                           "further pipelines that run with it (their topics are checked against each other)");
  add_overrides_option(validate_app, validate.overrides);
  add_format_option(validate_app, validate.format, complete);
  add_file_checks_flag(validate_app, validate.check_input_files);

  cli::RunCommand run;
  CLI::App* run_app = app.add_subcommand("run", "validate and run a pipeline");
  run_app->add_option("pipeline", run.pipeline, "pipeline YAML file")->required();
  add_overrides_option(run_app, run.overrides);
  run_app->add_option("--frames", run.frames, "stop after N frames (default: until every source ends)")
      ->type_name("N")
      ->check(count_at_least(1));
  run_app->add_option("--threads", run.threads, "worker threads (default 0: all cores)")
      ->type_name("N")
      ->check(count_at_least(0));
  run_app->add_option("--max-in-flight", run.max_in_flight,
                      "frames in the graph at once (default 0: twice the threads)")
      ->type_name("N")
      ->check(count_at_least(0));
  run_app->add_flag("--realtime", run.realtime,
                    "replay recorded data at its recorded rate (timed pipelines; default: as fast as possible)");
  run_app->add_flag("--live", run.live,
                    "run timed sources as live ones: paced at their rate, never waiting for the pipeline; "
                    "calls it cannot take are dropped and counted (live_dropped_count)");
  run_app->add_option("--live-buffer", run.live_buffer,
                      "with --live: the newest calls of a source one step carries (default 1)")
      ->type_name("N")
      ->check(count_at_least(1));
  add_file_checks_flag(run_app, run.check_input_files);
  run_app->add_option("--output", run.output_dir,
                      "folder for metrics.json, timing.json and relative output paths (default: .)")
      ->type_name("DIR");
  run_app->add_option("--trace", run.trace_file, "write a Chrome trace (Perfetto, chrome://tracing)")
      ->type_name("FILE");

  cli::CompareCommand compare;
  CLI::App* compare_app = app.add_subcommand(
      "compare",
      "run several pipelines on the same input frames and write a comparison report (summary.csv, "
      "summary.json, index.html)");
  compare_app->footer(
      "Each pipeline runs in turn into DIR/runs/<name>/ (its metrics.json, timing.json, trace.json and "
      "the files its stages write). The pipelines' source nodes must have the same stage and "
      "parameters after the overrides, or nothing runs. Exit status 1 when any pipeline is invalid or "
      "its run fails; the others are still run and reported. The charts need gnuplot.");
  compare_app->add_option("pipelines", compare.pipelines, "pipeline YAML files")->required()->expected(1, -1);
  add_overrides_option(compare_app, compare.overrides);
  compare_app->add_option("--frames", compare.frames, "stop every run after N frames (default: until its sources end)")
      ->type_name("N")
      ->check(count_at_least(1));
  compare_app->add_option("--threads", compare.threads, "worker threads per run (default 0: all cores)")
      ->type_name("N")
      ->check(count_at_least(0));
  compare_app->add_option("--max-in-flight", compare.max_in_flight,
                          "frames in the graph at once (default 0: twice the threads)")
      ->type_name("N")
      ->check(count_at_least(0));
  add_file_checks_flag(compare_app, compare.check_input_files);
  compare_app->add_option("--report", compare.report_dir, "folder for the report and the runs' outputs")
      ->type_name("DIR")
      ->required();
  compare_app->add_flag("--allow-different-inputs", compare.allow_different_inputs,
                        "run even when the pipelines' sources differ (a warning in the report)");
  compare_app->add_option("--images-per-folder", compare.images_per_folder,
                          "image rows shown per output folder in index.html (default 4)")
      ->type_name("N")
      ->check(count_at_least(1));

  cli::SweepCommand sweep;
  CLI::App* sweep_app = app.add_subcommand(
      "sweep",
      "run pipelines over a grid (or random samples) of parameter values and report how their metrics "
      "change (sweep.csv, sweep.json, summary.csv, index.html)");
  sweep_app->footer(
      "SPEC is a:b:step (b included) or v1,v2,... (YAML values). Each --over is an axis of the grid; a "
      "--with right after it varies together with it (as many values). Repeat r sets every int "
      "parameter named 'seed' to S + r. Runs go to DIR/runs/<pipeline>/p<point>-r<repeat>/, --jobs of "
      "them at once, each in a process of its own; a failing point is reported and the others go on; "
      "Ctrl-C keeps what finished. The charts need gnuplot.");
  sweep_app->add_option("pipelines", sweep.pipelines, "pipeline YAML files (one line per pipeline)")
      ->required()
      ->expected(1, -1);
  sweep_app
      ->add_option_function<std::string>(
          "--over", [&sweep](const std::string& v) { sweep.axes.emplace_back(true, v); },
          "an axis: NODE.KEY=a:b:step or NODE.KEY=v1,v2,... (repeatable: the grid is every combination)")
      ->type_name("NODE.KEY=SPEC")
      ->trigger_on_parse()
      ->allow_extra_args(false);
  sweep_app
      ->add_option_function<std::string>(
          "--with", [&sweep](const std::string& v) { sweep.axes.emplace_back(false, v); },
          "a parameter that varies together with the --over before it (as many values)")
      ->type_name("NODE.KEY=SPEC")
      ->trigger_on_parse()
      ->allow_extra_args(false);
  add_overrides_option(sweep_app, sweep.overrides);
  sweep_app->add_option("--samples", sweep.samples, "N random points instead of the grid")
      ->type_name("N")
      ->check(count_at_least(1));
  sweep_app->add_option("--repeat", sweep.repeat, "runs per point, seed S + r for repeat r (default 1)")
      ->type_name("N")
      ->check(count_at_least(1));
  sweep_app->add_option("--seed", sweep.seed, "S: the first repeat's seed, and the samples' (default 1)")
      ->type_name("S")
      ->check(count_at_least(0));
  sweep_app->add_option("--jobs", sweep.jobs, "runs at once, each a process (default 1)")
      ->type_name("N")
      ->check(count_at_least(1));
  sweep_app->add_option("--plot", sweep.plots,
                        "chart NODE.METRIC (repeatable; default: every metric that declares which way is better)")
      ->type_name("NODE.METRIC")
      ->allow_extra_args(false);
  sweep_app->add_option("--reference", sweep.references,
                        "a horizontal line on NODE.METRIC's charts, e.g. evaluate.mean_error_mm=3.62:paper")
      ->type_name("NODE.METRIC=VALUE[:LABEL]")
      ->allow_extra_args(false);
  sweep_app->add_option("--frames", sweep.frames, "stop every run after N frames (default: until its sources end)")
      ->type_name("N")
      ->check(count_at_least(1));
  sweep_app->add_option("--threads", sweep.threads, "worker threads per run (default 0: all cores)")
      ->type_name("N")
      ->check(count_at_least(0));
  sweep_app->add_option("--max-in-flight", sweep.max_in_flight,
                        "frames in the graph at once (default 0: twice the threads)")
      ->type_name("N")
      ->check(count_at_least(0));
  add_file_checks_flag(sweep_app, sweep.check_input_files);
  sweep_app->add_option("--report", sweep.report_dir, "folder for the tables, the page and the runs' outputs")
      ->type_name("DIR")
      ->required();

  cli::PluginsCommand plugins;
  CLI::App* plugins_app = app.add_subcommand("plugins", "list plugin files, their stages and load errors");
  add_format_option(plugins_app, plugins.format, complete);

  cli::DescribeCommand describe;
  CLI::App* describe_app =
      app.add_subcommand("describe", "show a stage's ports, parameters and metrics, or every stage's");
  CLI::Option* describe_stage = describe_app->add_option("stage", describe.stage, "registry name, e.g. io.video");
  CLI::Option* describe_all =
      describe_app->add_flag("--all", describe.all,
                             "every installed stage, by plugin, and the packet types: the stage "
                             "reference (docs/stages.md is `--all --format markdown`)");
  describe_stage->excludes(describe_all);
  add_format_option(describe_app, describe.format, complete, /*with_markdown=*/true);
  describe_app->add_option("-o,--output", describe.output, "write to FILE (atomically) instead of stdout")
      ->type_name("FILE");

  cli::GraphCommand graph;
  CLI::App* graph_app = app.add_subcommand("graph", "draw a pipeline as a Graphviz graph");
  graph_app->add_option("pipeline", graph.pipeline, "pipeline YAML file")->required();
  add_overrides_option(graph_app, graph.overrides);
  graph_app
      ->add_option("-o,--output", graph.output,
                   "FILE.dot or FILE.gv: DOT; FILE.svg, FILE.png, FILE.pdf: rendered by Graphviz "
                   "`dot` (default: DOT on stdout)")
      ->type_name("FILE")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            const std::string ext = fs::path(value).extension().string();
            if (ext == ".dot" || ext == ".gv" || ext == ".svg" || ext == ".png" || ext == ".pdf") return {};
            return "unknown graph format '" + ext + "' (use .dot, .gv, .svg, .png or .pdf)";
          },
          "FILE.{dot,gv,svg,png,pdf}"));

  cli::SchemaCommand schema;
  CLI::App* schema_app =
      app.add_subcommand("schema", "print a JSON Schema of the pipeline format with every installed stage");
  schema_app->add_option("-o,--output", schema.output, "write to FILE instead of stdout")->type_name("FILE");

  cli::LaunchCommand launch;
  CLI::App* launch_app =
      app.add_subcommand("launch", "run a group of pipelines, one process each (logs prefixed, Ctrl-C stops all)");
  launch_app->add_option("group", launch.group, "group YAML file (pipelines: [{name, pipeline}])")->required();
  launch_app->add_option("--output", launch.output_dir, "folder of the pipelines' outputs, DIR/<name> (default: .)")
      ->type_name("DIR");

  cli::DataCommand data;
  CLI::App* data_app = app.add_subcommand(
      "data", "the public data sets the pipelines read (share/datasets.yaml): list them, verify a copy");
  data_app->require_subcommand(1);
  data_app->footer(
      "DIR defaults to ${data} as the pipelines see it (--var data=DIR, VISIONPIPE_DATA, else "
      "~/.local/share/visionpipe/data). verify checks each set found in DIR (or each --dataset, which "
      "must be there): the files its layout requires and, where the catalogue lists checksums, every "
      "listed file's SHA-256; exit 1 on any difference or when no set is found. Nothing is downloaded.");
  CLI::App* data_list_app = data_app->add_subcommand("list", "the catalogue, and which sets DIR holds");
  CLI::App* data_verify_app = data_app->add_subcommand("verify", "check the sets in DIR against the catalogue");
  for (CLI::App* sub : {data_list_app, data_verify_app}) {
    sub->add_option("folder", data.folder, "the data folder DIR")->type_name("DIR");
    sub->add_option("--dataset", data.datasets, "only this set (repeatable)")
        ->type_name("NAME")
        ->allow_extra_args(false);
    sub->add_option("--catalogue", data.catalogue, "another catalogue file (default: the installed share/datasets.yaml)")
        ->type_name("FILE");
    add_format_option(sub, data.format, complete);
  }

  // Hidden (no group): the bash completion's questions, see complete.cpp.
  CLI::App* complete_app = app.add_subcommand("complete", "words for the shell completion")->group("");
  complete_app->require_subcommand(1);
  CLI::App* complete_commands = complete_app->add_subcommand("commands", "the sub-commands (of COMMAND...)");
  complete_commands->add_option("command", complete.command, "sub-command path (none: the top level)");
  complete_commands->final_callback([&complete] { complete.what = cli::CompleteCommand::What::kCommands; });
  CLI::App* complete_options = complete_app->add_subcommand("options", "a command's options");
  complete_options->add_option("command", complete.command, "sub-command path (none: the global options)");
  complete_options->final_callback([&complete] { complete.what = cli::CompleteCommand::What::kOptions; });
  complete_app->add_subcommand("stages", "the installed stages")->final_callback([&complete] {
    complete.what = cli::CompleteCommand::What::kStages;
  });
  CLI::App* complete_nodes = complete_app->add_subcommand("nodes", "NODE.KEY of the pipelines' parameters");
  complete_nodes->add_option("pipelines", complete.pipelines, "pipeline YAML files")->required()->expected(1, -1);
  complete_nodes->final_callback([&complete] { complete.what = cli::CompleteCommand::What::kNodes; });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 reports `visionpipe frobnicate` as "a subcommand is required"; name the word instead.
    const std::vector<std::string> unparsed = app.remaining();
    if (dynamic_cast<const CLI::RequiredError*>(&e) && !unparsed.empty() && !unparsed.front().empty() &&
        unparsed.front()[0] != '-') {
      std::cerr << "unknown command '" << unparsed.front()
                << "' (commands: validate, run, compare, sweep, launch, plugins, describe, graph, schema, data)\n"
                   "Run with --help for more information.\n";
      return cli::kExitUsage;
    }
    const int status = app.exit(e);  // prints help, the version, or the error
    return status == 0 ? cli::kExitOk : cli::kExitUsage;
  }

  if (describe_app->parsed() && describe.stage.empty() && !describe.all) {
    std::cerr << "describe: name a STAGE, or --all for every stage\nRun with --help for more information.\n";
    return cli::kExitUsage;
  }

  // Log lines go to stderr: stdout carries the command's output (DOT, JSON, tables).
  auto logger = spdlog::stderr_color_mt("visionpipe");
  spdlog::set_default_logger(logger);
  spdlog::set_level(global.verbose ? spdlog::level::debug : spdlog::level::info);

  try {
    if (validate_app->parsed()) return cli::cmd_validate(global, validate);
    if (run_app->parsed()) return cli::cmd_run(global, run);
    if (compare_app->parsed()) return cli::cmd_compare(global, compare);
    if (sweep_app->parsed()) return cli::cmd_sweep(global, sweep);
    if (plugins_app->parsed()) return cli::cmd_plugins(global, plugins);
    if (describe_app->parsed()) return cli::cmd_describe(global, describe);
    if (graph_app->parsed()) return cli::cmd_graph(global, graph);
    if (schema_app->parsed()) return cli::cmd_schema(global, schema);
    if (launch_app->parsed()) return cli::cmd_launch(global, launch);
    if (data_app->parsed()) {
      data.verify = data_verify_app->parsed();
      return cli::cmd_data(global, data);
    }
    if (complete_app->parsed()) return cli::cmd_complete(global, complete);
  } catch (const std::exception& e) {
    // Commands report expected failures themselves; this is the last line of defence.
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    return cli::kExitFailure;
  }
  std::cerr << "visionpipe: no command given\n";
  return cli::kExitUsage;
}
