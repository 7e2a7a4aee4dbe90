// SPDX-License-Identifier: MIT
// Command-line options of vorton-demo. Flags override the scene file.
//
// Every flag is one entry of a table: SettingFlags() for the flags that change the simulation (each also a
// `--compare` key when marked so), DemoFlags() for output and rendering. --help is generated from the
// tables, so a new flag is one entry. The rule: a flag either takes effect or is an error that says why
// ("--diffusivity 0.1: heat is off in this scene; turn it on with --heat or in the scene file"), checked
// after the scene is loaded and all flags are applied (order on the command line does not matter).
#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "scene.h"

namespace vorton::demo {

/// A flag that changes the scene: --KEY VALUE, or --KEY alone when `value` is null (a switch).
struct SettingFlag {
    const char* key;    ///< "theta": the flag --theta and, with compareKey, the --compare key theta=.
    const char* value;  ///< Placeholder shown by --help ("X"), or nullptr for a switch.
    const char* help;   ///< One line for --help.
    /// Parses `value` and applies it to the scene; errors name `flag` and the value (exit 2).
    Status (*apply)(const std::string& flag, const std::string& value, io::Scene* scene);
    /// Why the flag cannot change anything with the scene's final settings ("" = it does). nullptr: always does.
    std::string (*noEffect)(const io::Scene& scene);
    bool compareKey;  ///< Also accepted as a --compare key.
    bool preset = false;  ///< A preset of several settings: applied before the other flags, which override it.
};
const std::vector<SettingFlag>& SettingFlags();
/// The entry for `key` (without dashes), or nullptr.
const SettingFlag* FindSettingFlag(const std::string& key);

struct Options;
/// A flag of the demo itself (output, rendering, information): --NAME [VALUES...].
struct DemoFlag {
    const char* name;   ///< "--frames".
    const char* value;  ///< Placeholder(s) shown by --help, e.g. "DIR" or "K DIR"; nullptr for a switch.
    int arity;          ///< Number of values (0, 1 or 2).
    const char* help;   ///< One or more lines for --help ('\n' separated).
    Status (*parse)(const std::string& flag, const std::vector<std::string>& values, Options* o);
};
const std::vector<DemoFlag>& DemoFlags();

struct Options {
    std::string scene;  ///< Built-in name or file; empty = default scene.
    /// Simulation flags in the order given (entries of SettingFlags() and their values), applied to the
    /// scene by ApplyOptions.
    std::vector<std::pair<const SettingFlag*, std::string>> settings;
    long vortons = -1;  ///< -1 = as in the scene.
    long tracers = -1;
    int saveEvery = 0;        ///< --save-every K DIR: a snapshot every K steps (0 = none).
    std::string saveDir;      ///< DIR of --save-every: DIR/snapshot_<step>.vsnap.
    std::string restorePath;  ///< --restore FILE: continue from a snapshot (same scene and flags).
    std::string statsPath;
    bool hash = false;
    bool noRender = false;
    bool quiet = false;
    // Rendering (demo/render).
    std::string framesDir = "frames";
    bool writeFrames = true;  ///< PNG frames on disk: always without --video, with --video only if --frames is given.
    std::string video;        ///< --video FILE.mp4|.webm|.gif: frames piped to ffmpeg (demo/video.h).
    std::string fps;          ///< --fps: frames per second of the video; empty = 30 / every.
    int every = 0;  ///< 0 = automatic: 1, or enough to keep a long run near 150 frames (AutoEvery).
    int width = 640, height = 480;
    int pathlines = -1;  ///< Tracked particles with a path line; -1 = automatic (256, or 40 in --compare).
    int pathLength = 32;
    std::string camera = "orbit";
    std::string compare;  ///< Comma-separated list of method[:key=value...] settings.
    enum class Info { None, Help, Version, ListScenes } info = Info::None;
    std::set<std::string> given;  ///< Every flag on the command line ("--frames"), for the no-effect checks.
};

/// Parses argv; on error returns InvalidArgument naming the flag and the bad value. Also refuses flags
/// that cannot take effect together (e.g. --size with --no-render, --fps without --video).
Status ParseOptions(int argc, char** argv, Options* out);
/// Applies a --compare `key=value` (a SettingFlag with compareKey) to the scene, e.g. mollify=off, theta=0.3.
Status ApplyOverride(const std::string& key, const std::string& value, io::Scene* scene);
/// Applies the simulation-side flags of `o` to the scene (the demo's own defaults first, then the flags in
/// order) and validates the settings. With `checkEffect`, a flag that cannot change this scene is an error.
Status ApplyOptions(const Options& o, io::Scene* scene, bool checkEffect = true);
/// Why `flag` (a SettingFlag) has no effect on `scene`, as the error message "--KEY VALUE: why", or ok.
Status CheckEffect(const SettingFlag& flag, const std::string& value, const io::Scene& scene);
/// --vortons / --tracers on a scene that has nothing to scale: an error saying so (ok otherwise).
Status CheckCounts(const Options& o, const io::Scene& scene);
std::string UsageText();

}  // namespace vorton::demo
