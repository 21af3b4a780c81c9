-- 0003_profiles_releases (issue 15): label profiles, a versioned document kind like maps and
-- vehicles, and what a release was made with: the label profile of its exports and the signed
-- manifest over every export format (server/signing/release_manifest.h). Versions released
-- before this migration have no row in calibration_releases (their downloads are unsigned).

CREATE TABLE label_profiles (
  name TEXT NOT NULL,
  version INTEGER NOT NULL CHECK (version >= 1),
  sha256 TEXT NOT NULL,
  content TEXT NOT NULL,
  created_by TEXT NOT NULL,
  created_at TEXT NOT NULL,
  PRIMARY KEY (name, version),
  UNIQUE (name, sha256)
) STRICT;

-- One row per release signed by this server: written with the release, never changed.
-- `manifest` holds the exact bytes that `signature` (base64 of 64 Ed25519 bytes by key
-- `key_id`) signs; profile_name/profile_version are NULL for the built-in default profile.
CREATE TABLE calibration_releases (
  name TEXT NOT NULL,
  version INTEGER NOT NULL,
  profile_name TEXT,
  profile_version INTEGER,
  key_id TEXT NOT NULL,
  manifest TEXT NOT NULL,
  signature TEXT NOT NULL,
  PRIMARY KEY (name, version),
  FOREIGN KEY (name, version) REFERENCES calibrations (name, version),
  FOREIGN KEY (profile_name, profile_version) REFERENCES label_profiles (name, version),
  CHECK ((profile_name IS NULL) = (profile_version IS NULL))
) STRICT;

CREATE TRIGGER calibration_releases_immutable
BEFORE UPDATE ON calibration_releases
BEGIN
  SELECT RAISE(ABORT, 'a signed release cannot change');
END;
CREATE TRIGGER calibration_releases_no_delete
BEFORE DELETE ON calibration_releases
BEGIN
  SELECT RAISE(ABORT, 'signed releases are never deleted');
END;
