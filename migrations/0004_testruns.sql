-- 0004_testruns: measured test-cell runs (issue 14) as versioned documents. `content` is the
-- canonical JSON (the resolved vehicle, calibration and cycle versions, the meta, the
-- channels used and the measured summary; its SHA-256 in `sha256`); the uploaded file's
-- bytes are kept beside it in testrun_files, one row per version, never changed.
CREATE TABLE testruns (
  name TEXT NOT NULL,
  version INTEGER NOT NULL CHECK (version >= 1),
  sha256 TEXT NOT NULL,
  content TEXT NOT NULL,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL,
  PRIMARY KEY (name, version),
  UNIQUE (name, sha256)
) STRICT;

CREATE TABLE testrun_files (
  name TEXT NOT NULL,
  version INTEGER NOT NULL,
  file_name TEXT NOT NULL,
  sha256 TEXT NOT NULL,
  bytes BLOB NOT NULL,
  PRIMARY KEY (name, version),
  FOREIGN KEY (name, version) REFERENCES testruns (name, version)
) STRICT;

CREATE TRIGGER testrun_files_immutable
BEFORE UPDATE ON testrun_files
BEGIN
  SELECT RAISE(ABORT, 'test-run files are immutable');
END;
