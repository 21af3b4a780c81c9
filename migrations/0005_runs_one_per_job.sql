-- 0005_runs_one_per_job: a simulate job stores one run, however often it runs. A job that a
-- crash cut short after its run was stored runs again after the restart; before this
-- migration that stored a second run. Duplicates stored so are removed here, keeping each
-- job's newest run (the one its result names: the attempt that finished), and a unique
-- index makes the run of a job one row; storage::InsertRun answers the stored run's id
-- when the job has one already.
DELETE FROM run_timeseries
WHERE run_id IN (SELECT r.id FROM runs r WHERE EXISTS (SELECT 1 FROM runs n WHERE n.job_id = r.job_id AND n.id > r.id));
DELETE FROM runs
WHERE EXISTS (SELECT 1 FROM runs n WHERE n.job_id = runs.job_id AND n.id > runs.id);
DROP INDEX runs_by_job;
CREATE UNIQUE INDEX runs_one_per_job ON runs (job_id);
