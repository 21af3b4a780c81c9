-- 0007_map_sources (issue 17): where a map version came from, so two maps of the same
-- component (a raw ADVISOR grid and the contract JSON built from it) can be told apart.
-- `source` is a sentence written once when the version is first stored ("contract JSON
-- json/maps/engine-saturn-1p9l.json, imported by hevcal import"; "upload: grid CSVs
-- fuel_gps=fuel_rate_g_per_s.csv, ..."); versions stored before this migration have none.
CREATE TABLE map_sources (
  kind TEXT NOT NULL,
  name TEXT NOT NULL,
  version INTEGER NOT NULL,
  source TEXT NOT NULL,
  PRIMARY KEY (kind, name, version),
  FOREIGN KEY (kind, name, version) REFERENCES maps (kind, name, version)
) STRICT;
