-- One stored episode and what re-simulating it needs besides its
-- experiment's spec (analysis/common/sql/stored_run.sql): the trial's
-- repeat and seed, and how it ended.
-- Parameter :episode_id = v_episode.episode_id.
SELECT experiment_id,
       experiment,
       condition,
       context,
       outcome,
       repeat_index,
       seed,
       status,
       coalesce(failure_reason, '') AS failure_reason
FROM v_episode
WHERE episode_id = :episode_id;
