-- 0006_validations_release_gate (issue 12): the release gate's evidence, and runs that say
-- which vehicle they were made on.
--
-- runs: a validate job stores one run per checklist case, so a job's runs are numbered by
-- `job_part` (0 for the one run of a simulate job) and one row per (job, part) replaces
-- 0005's one row per job (storage::InsertRun answers the stored run of a part that ran
-- before a crash). `vehicle_mismatch` is NULL when the run used the vehicle its calibration
-- was made for, else a sentence naming both (the request said allow_other_vehicle).
ALTER TABLE runs ADD COLUMN job_part INTEGER NOT NULL DEFAULT 0 CHECK (job_part >= 0);
ALTER TABLE runs ADD COLUMN vehicle_mismatch TEXT;
DROP INDEX runs_one_per_job;
CREATE UNIQUE INDEX runs_one_per_job_part ON runs (job_id, job_part);

-- One row per finished validate job: the checklist report (JSON of server/jobs/validate_job.cc,
-- each case with its run id), whether every gated check passed, the params it ran with and
-- the vehicle it ran on. The newest row of a version is its latest validation, the one the
-- release gate reads. Written once, never changed.
CREATE TABLE calibration_validations (
  job_id INTEGER PRIMARY KEY REFERENCES jobs (id),
  name TEXT NOT NULL,
  version INTEGER NOT NULL,
  vehicle_name TEXT NOT NULL,
  vehicle_version INTEGER NOT NULL,
  vehicle_mismatch TEXT,
  passed INTEGER NOT NULL CHECK (passed IN (0, 1)),
  report TEXT NOT NULL,
  params TEXT NOT NULL,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL,
  FOREIGN KEY (name, version) REFERENCES calibrations (name, version)
) STRICT;
CREATE INDEX calibration_validations_by_version ON calibration_validations (name, version, job_id);

CREATE TRIGGER calibration_validations_immutable
BEFORE UPDATE ON calibration_validations
BEGIN
  SELECT RAISE(ABORT, 'a validation cannot change');
END;
CREATE TRIGGER calibration_validations_no_delete
BEFORE DELETE ON calibration_validations
BEGIN
  SELECT RAISE(ABORT, 'validations are never deleted');
END;

-- What the gate saw at release: the validation it passed on (NULL: none), and the reason a
-- releaser gave to release without a passed validation (NULL: the gate passed). Part of the
-- immutable release row.
ALTER TABLE calibration_releases ADD COLUMN validation_job_id INTEGER REFERENCES jobs (id);
ALTER TABLE calibration_releases ADD COLUMN override_reason TEXT;
