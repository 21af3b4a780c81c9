-- 0008_dp_timeseries (issue 17): a dp job keeps its optimal trajectory's time series
-- (engine and motor speed and torque, gear, SOC, time, ... one row per step) the way a
-- run's is kept in run_timeseries, so the optimum's operating points can be shown on the
-- maps beside a calibration's runs. One row per succeeded dp job, written once.
CREATE TABLE dp_timeseries (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (id),
  csv TEXT NOT NULL,
  json TEXT NOT NULL
) STRICT;
