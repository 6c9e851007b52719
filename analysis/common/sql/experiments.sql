-- Every experiment in the database with its identity and episode counts:
-- what a report selects from (by id, spec hash prefix or name) and shows in
-- its header. No parameter.
SELECT x.experiment_id,
       x.name,
       x.spec_file,
       x.spec_hash,
       x.git_commit,
       x.tracer_version,
       x.created_utc,
       x.seed,
       count(e.episode_id)                     AS episodes,
       coalesce(sum(e.status = 'done'), 0)     AS episodes_done
FROM v_experiment x
LEFT JOIN v_episode e ON e.experiment_id = x.experiment_id
GROUP BY x.experiment_id
ORDER BY x.experiment_id;
