-- One stored episode and what re-simulating it needs: its experiment's
-- spec (as given and its absolute path), overrides, identity, the trial's
-- repeat and seed, and how it ended.
-- Parameter :episode_id = v_episode.episode_id.
SELECT e.experiment_id,
       e.experiment,
       e.condition,
       e.context,
       e.outcome,
       e.repeat_index,
       e.seed,
       e.status,
       coalesce(e.failure_reason, '') AS failure_reason,
       x.spec_file,
       coalesce(x.spec_path, '') AS spec_path,
       x.spec_hash,
       coalesce(x.identity_hash, '') AS identity_hash,
       x.overrides_json
FROM v_episode e
JOIN v_experiment x ON x.experiment_id = e.experiment_id
WHERE e.episode_id = :episode_id;
