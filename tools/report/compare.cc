#include "tools/report/compare.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/analysis/run_data.h"
#include "tools/launch/child_process.h"
#include "tools/report/report.h"

namespace dnmpc::report {
namespace {

namespace fs = std::filesystem;

void flattenNode(const YAML::Node& node, const std::string& path,
                 std::map<std::string, std::string>* out) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      flattenNode(entry.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      flattenNode(node[i], path + "[" + std::to_string(i) + "]", out);
    }
  } else if (node.IsScalar()) {
    (*out)[path] = node.Scalar();
  } else {
    (*out)[path] = "~";
  }
}

void flattenJson(const Json& value, const std::string& path, std::map<std::string, double>* out) {
  if (value.is_object()) {
    for (const auto& [key, child] : value.items()) {
      flattenJson(child, path.empty() ? key : path + "." + key, out);
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      flattenJson(value[i], path + "[" + std::to_string(i) + "]", out);
    }
  } else if (value.is_boolean()) {
    (*out)[path] = value.get<bool>() ? 1.0 : 0.0;
  } else if (value.is_number()) {
    (*out)[path] = value.get<double>();
  } else if (value.is_null()) {
    (*out)[path] = std::nan("");  // "not measured"
  }
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RunDataError(path + ": cannot be read; expected a run's scenario.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string number(double value) {
  if (std::isnan(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string cell(const std::map<std::string, std::string>& values, const std::string& key) {
  const auto found = values.find(key);
  return found == values.end() ? "(absent)" : "`" + found->second + "`";
}

// <stem>_data/series_<label>.csv and compare_info.json, then plot_compare.py draws
// <stem>_figures/*.png. Fills result->figures, or result->plot_note with the reason there are
// none (exit_code 3 when the script failed).
void plotComparison(const CompareOptions& options, CompareResult& result,
                    const std::vector<RunSeries>& series, const std::vector<double>& safety_radius_m,
                    std::ostream& log) {
  std::string script = options.plot_script;
  if (script.empty()) {
    const std::string run_script = findPlotScript(options.executable_path);
    if (!run_script.empty()) script = (fs::path(run_script).parent_path() / "plot_compare.py").string();
  }
  std::error_code error;
  if (script.empty() || !fs::is_regular_file(script, error)) {
    result.plot_note = "the plotting script tools/report/plot_compare.py was not found.";
  } else if (!pythonHasMatplotlib(options.python)) {
    result.plot_note = options.python +
                       " cannot import matplotlib and numpy (Debian: apt-get install "
                       "python3-matplotlib); the tables are complete without them.";
  } else {
    const fs::path out(options.out_path);
    const fs::path stem = out.parent_path() / out.stem();
    const std::string data_dir = stem.string() + "_data";
    const std::string figures_dir = stem.string() + "_figures";
    fs::create_directories(data_dir, error);
    if (error) throw std::runtime_error("cannot create '" + data_dir + "': " + error.message());
    Json info = Json::object();
    info["figures_directory"] = figures_dir;
    info["runs"] = Json::array();
    for (std::size_t i = 0; i < result.runs.size(); ++i) {
      const std::string label(1, static_cast<char>('A' + i));
      const std::string series_path = data_dir + "/series_" + label + ".csv";
      writeSeriesCsv(series_path, series[i]);
      Json run = Json::object();
      run["label"] = label;
      run["directory"] = result.runs[i].directory;
      run["scenario"] = result.runs[i].scenario_name;
      run["series"] = series_path;
      run["safety_radius_m"] = safety_radius_m[i];
      info["runs"].push_back(run);
    }
    const std::string info_path = data_dir + "/compare_info.json";
    writeText(info_path, info.dump(2));
    std::string output;
    const int status = runToCompletion({options.python, script, info_path}, &output);
    if (!output.empty()) log << output;
    if (status != 0) {
      result.plot_note = "the plotting script failed (exit " + std::to_string(status) + "): " + output;
      result.exit_code = 1;
    } else {
      for (const char* name : {"compare_trajectories.png", "compare_separation.png"}) {
        const std::string path = figures_dir + "/" + name;
        if (fs::is_regular_file(path, error)) result.figures.push_back(path);
      }
    }
  }
  if (result.figures.empty()) log << "dnmpc-report: warning: no figures: " << result.plot_note << "\n";
}

}  // namespace

std::map<std::string, std::string> flattenYaml(const std::string& yaml_text) {
  std::map<std::string, std::string> out;
  flattenNode(YAML::Load(yaml_text), "", &out);
  return out;
}

CompareResult writeComparison(const CompareOptions& options, std::ostream& log) {
  if (options.runs.size() < 2) {
    throw std::invalid_argument("--compare needs at least two run directories, got " +
                                std::to_string(options.runs.size()));
  }
  CompareResult result;
  std::vector<RunSeries> series;
  std::vector<double> safety_radius_m;
  for (const std::string& directory : options.runs) {
    const LoadedRun loaded = loadRun(directory);
    const ScenarioSettings& scenario = loaded.scenario;
    ComparedRun run;
    run.directory = directory;
    run.scenario_name = scenario.name;
    run.scenario = flattenYaml(readText(directory + "/scenario.yaml"));
    const RunAnalysis analysis = analyseRun(scenario, loaded.data, options.metrics);
    flattenJson(metricsToJson(analysis), "", &run.metrics);
    series.push_back(analysis.series);
    safety_radius_m.push_back(scenario.collision.safety_radius_m);
    log << "dnmpc-report: analysed " << directory << "\n";
    result.runs.push_back(std::move(run));
  }

  // Scenario keys that are not the same in every run (absent counts as a value).
  std::set<std::string> keys;
  for (const ComparedRun& run : result.runs) {
    for (const auto& [key, value] : run.scenario) keys.insert(key);
  }
  for (const std::string& key : keys) {
    const std::string first = cell(result.runs.front().scenario, key);
    for (const ComparedRun& run : result.runs) {
      if (cell(run.scenario, key) != first) {
        result.differing_keys.push_back(key);
        break;
      }
    }
  }

  std::ostringstream md;
  md << "# Runs compared\n\n| | run | scenario |\n|---|---|---|\n";
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    md << "| " << static_cast<char>('A' + i) << " | `" << result.runs[i].directory << "` | "
       << result.runs[i].scenario_name << " |\n";
  }
  md << "\n## Scenario differences\n\n";
  if (result.differing_keys.empty()) {
    md << "The scenario files agree in every key.\n";
  } else {
    md << "The scenarios differ in " << result.differing_keys.size()
       << (result.differing_keys.size() == 1 ? " key" : " keys")
       << "; the metrics below differ for these reasons (and, in real time, for timing).\n\n| key |";
    for (std::size_t i = 0; i < result.runs.size(); ++i) md << " " << static_cast<char>('A' + i) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < result.runs.size(); ++i) md << "---|";
    md << "\n";
    for (const std::string& key : result.differing_keys) {
      md << "| `" << key << "` |";
      for (const ComparedRun& run : result.runs) md << " " << cell(run.scenario, key) << " |";
      md << "\n";
    }
  }
  md << "\n## Metrics\n\nEvery number of `metrics.json` (dnmpc-report's analysis, recomputed"
        " here); the difference columns are each run minus run A; **bold** rows differ.\n\n"
        "| metric |";
  for (std::size_t i = 0; i < result.runs.size(); ++i) md << " " << static_cast<char>('A' + i) << " |";
  for (std::size_t i = 1; i < result.runs.size(); ++i) {
    md << " " << static_cast<char>('A' + i) << " - A |";
  }
  md << "\n|---|";
  for (std::size_t i = 0; i < 2 * result.runs.size() - 1; ++i) md << "---|";
  md << "\n";
  std::set<std::string> metric_keys;
  for (const ComparedRun& run : result.runs) {
    for (const auto& [key, value] : run.metrics) metric_keys.insert(key);
  }
  for (const std::string& key : metric_keys) {
    std::vector<double> values;
    for (const ComparedRun& run : result.runs) {
      const auto found = run.metrics.find(key);
      values.push_back(found == run.metrics.end() ? std::nan("") : found->second);
    }
    bool differs = false;
    for (double value : values) {
      const bool both_nan = std::isnan(value) && std::isnan(values.front());
      differs = differs || (!both_nan && value != values.front());
    }
    md << "| " << (differs ? "**" + key + "**" : key) << " |";
    for (double value : values) md << " " << number(value) << " |";
    for (std::size_t i = 1; i < values.size(); ++i) md << " " << number(values[i] - values.front()) << " |";
    md << "\n";
  }
  if (options.plots) plotComparison(options, result, series, safety_radius_m, log);
  md << "\n## Figures\n\n";
  if (result.figures.empty()) {
    md << "No figures: " << result.plot_note << "\n";
  } else {
    const fs::path base = fs::path(options.out_path).parent_path();
    for (const std::string& figure : result.figures) {
      const std::string relative = fs::path(figure).lexically_relative(base.empty() ? "." : base).string();
      md << "![" << fs::path(figure).stem().string() << "](" << relative << ")\n\n";
    }
  }
  result.markdown = md.str();
  writeText(options.out_path, result.markdown);
  log << "dnmpc-report: wrote " << options.out_path << " (" << result.runs.size() << " runs, "
      << result.differing_keys.size() << " scenario keys differ, " << metric_keys.size()
      << " metrics)\n";
  return result;
}

}  // namespace dnmpc::report
