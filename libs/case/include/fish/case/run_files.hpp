// The names of what a run folder holds (man fishrun): fishmesh writes mesh/, fishrun the
// resolved case, meta.json, the series, checkpoints, fields and surfaces, fishpost post/. One
// list, so that the writers, the readers and `fishrun --force` (which removes an earlier run's
// outputs first) name the same files.
#pragma once

namespace fish::run_files {

inline constexpr const char* mesh = "mesh";                        // fishmesh's surfaces
inline constexpr const char* resolved_case = "case.resolved.yaml"; // the case as run
inline constexpr const char* meta = "meta.json";
inline constexpr const char* series = "series.csv";
inline constexpr const char* checkpoint = "checkpoint";            // a folder, one file a step
inline constexpr const char* fields = "fields";                    // the backend's frames, a folder each
inline constexpr const char* fields_pvd = "fields.pvd";
inline constexpr const char* surfaces = "surfaces";                // the bodies' surfaces, .vtp
inline constexpr const char* surfaces_pvd = "surfaces.pvd";
inline constexpr const char* post = "post";                        // fishpost's images and plots
inline constexpr const char* lock = ".fishrun.lock";              // held by the fishrun writing the folder

// What fishrun writes (all of it, and any *.tmp an interrupted write left, goes first when a run
// starts afresh with --force; mesh/ and post/ stay).
inline constexpr const char* run_outputs[] = {resolved_case, meta, series, checkpoint, fields, fields_pvd, surfaces, surfaces_pvd};

}  // namespace fish::run_files
