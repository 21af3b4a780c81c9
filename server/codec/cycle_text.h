// Drive cycles from CSV/TSV tables, through the tolerant reader of
// server/codec/delimited_text.h (the EPA dynamometer-schedule text and JSON stay in
// model_json.h, which picks the form by content).
//
// CycleFromTable accepts:
// - UTF-8 with or without BOM; ',', ';' (with decimal commas) or tab separators (.csv, .tsv).
// - A time column named time_s, time, t_s, time_ms, cycSecs, secs, seconds, test time or
//   elapsed time; its unit from the header ("time [s]", "Time (ms)"), a units row, or the name
//   (_s, _ms; cycSecs = s); s, ms, min or h; seconds when none is given.
// - A speed column named speed_mps, speed_kph, speed_kmh, speed_mph, cycMps, speed,
//   vehicle speed, target speed or velocity; its unit from the header or units row, else
//   from the name (cycMps = m/s). A bare "speed" with no unit is refused. When several
//   speed columns are present, m/s wins over km/h over mph (as before).
// - Optional grade: cycGrade, grade (rise/run, FASTSim's convention), grade_pct or a grade
//   column with unit "%"; kept in the DriveCycle (see core/drive_cycle.h).
// - Other columns (phase, acceleration, distance, ...) are ignored, text or not.
// - A speed-only trace (no time column): the step comes from CycleTextOptions::step_s or
//   from a comment line "# step_s: 0.1" (or "# step_s = 0.1"); the trace starts at 0 s.
// Refused, with the line named: no header, no speed column, a speed or time column without
// a usable unit, a speed-only trace without a step, a missing or non-numeric value in a
// used column. Shape checks (time strictly increasing, speed within 0–150 m/s) are
// DriveCycle::Create's.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_CYCLE_TEXT_H_
#define HEVCAL_SERVER_CODEC_CYCLE_TEXT_H_

#include <optional>
#include <string>
#include <string_view>

#include "core/drive_cycle.h"
#include "core/status.h"

namespace hevcal::codec {

struct CycleTextOptions {
  std::optional<double> step_s;  // the step of a speed-only trace
};

// The tolerant CSV/TSV importer (model_json.h's CycleFromCsv and CycleFromText use it).
Result<DriveCycle> CycleFromTable(std::string_view text, std::string name, const CycleTextOptions& options = {});

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_CYCLE_TEXT_H_
