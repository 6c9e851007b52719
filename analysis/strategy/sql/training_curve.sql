-- The training curve of one `tracer train` run (docs/analysis.md, "tracer
-- report training"): per ARS iteration the episode scores, falls and
-- failures of its curve row, and the rollouts that reached the goal,
-- counted from the rollout rows.
-- Parameter :run = training_run_id (one run per training database).
SELECT i.iteration,
       i.mean_return,
       i.max_return,
       i.min_return,
       i.episodes,
       i.falls,
       i.failures,
       i.wall_time_s,
       (SELECT count(*) FROM v_training_rollout r
         WHERE r.training_run_id = i.training_run_id AND r.iteration = i.iteration AND r.outcome = 'goal') AS goals
FROM v_training_iteration i
WHERE i.training_run_id = :run
ORDER BY i.iteration;
