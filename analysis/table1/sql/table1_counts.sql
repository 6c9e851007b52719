-- Table I counts in plain SQL (the report computes the same numbers and a
-- test checks that they agree). For each objective i, the condition whose
-- role is its anchor (anchor:motion, ...) against the one whose role is
-- balanced, per context, whatever the conditions are named:
--   reward side (C̄_i): over the contexts where both have completed episodes
--     (status 'done', whatever their outcome); reward_better: C̄_i(anchor) <
--     C̄_i(balanced); reward_ties: equal.
--   physical side (the matching outcome, lower is better): only over the
--     contexts where every stored episode of both reached the goal; a context
--     with a fall, timeout or failed episode on either side is excluded and
--     counted in physical_excluded. Completion time ties when the difference
--     is under one decision step (timing/dt_decision_s); other outcomes tie
--     only when equal.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
WITH ep AS (
  SELECT e.episode_id, k.role, e.context,
         e.status = 'done' AS done,
         e.status = 'done' AND e.outcome = 'goal' AS goal,
         e.completion_time_s, e.roll_rms_rad, e.pitch_rms_rad, e.energy_J,
         avg(d.c_m) AS cm, avg(d.c_s) AS cs, avg(d.c_e) AS ce
  FROM v_episode e
  JOIN v_condition k ON k.experiment_id = e.experiment_id AND k.name = e.condition
  LEFT JOIN v_decision d USING (episode_id)
  WHERE e.experiment_id = :experiment_id AND k.role IS NOT NULL
  GROUP BY e.episode_id
),
m AS (
  SELECT role, context,
         sum(done) AS n_done,
         sum(goal) = count(*) AS all_goal,
         avg(CASE WHEN done THEN cm END) AS cbar_m,
         avg(CASE WHEN done THEN cs END) AS cbar_s,
         avg(CASE WHEN done THEN ce END) AS cbar_e,
         avg(CASE WHEN goal THEN completion_time_s END) AS t,
         avg(CASE WHEN goal THEN roll_rms_rad END) AS roll,
         avg(CASE WHEN goal THEN pitch_rms_rad END) AS pitch,
         avg(CASE WHEN goal THEN energy_J END) AS energy
  FROM ep
  GROUP BY role, context
),
band AS (
  SELECT coalesce((SELECT CAST(value_json AS REAL) FROM v_param
                   WHERE experiment_id = :experiment_id AND scope = 'timing' AND name = 'dt_decision_s'), 0.2) AS dt
),
pairs AS (
  SELECT 'motion' AS objective, 'completion_time_s' AS outcome, a.context,
         a.n_done > 0 AND b.n_done > 0 AS reward_compared, a.cbar_m - b.cbar_m AS dr,
         a.all_goal AND b.all_goal AS physical_compared, a.t - b.t AS dp, (SELECT dt FROM band) AS tie_band
  FROM m a JOIN m b ON a.context = b.context AND a.role = 'anchor:motion' AND b.role = 'balanced'
  UNION ALL
  SELECT 'stability', 'pitch_rms_rad', a.context, a.n_done > 0 AND b.n_done > 0, a.cbar_s - b.cbar_s,
         a.all_goal AND b.all_goal, a.pitch - b.pitch, 0.0
  FROM m a JOIN m b ON a.context = b.context AND a.role = 'anchor:stability' AND b.role = 'balanced'
  UNION ALL
  SELECT 'stability', 'roll_rms_rad', a.context, a.n_done > 0 AND b.n_done > 0, a.cbar_s - b.cbar_s,
         a.all_goal AND b.all_goal, a.roll - b.roll, 0.0
  FROM m a JOIN m b ON a.context = b.context AND a.role = 'anchor:stability' AND b.role = 'balanced'
  UNION ALL
  SELECT 'energy', 'energy_J', a.context, a.n_done > 0 AND b.n_done > 0, a.cbar_e - b.cbar_e,
         a.all_goal AND b.all_goal, a.energy - b.energy, 0.0
  FROM m a JOIN m b ON a.context = b.context AND a.role = 'anchor:energy' AND b.role = 'balanced'
)
SELECT objective,
       outcome,
       sum(reward_compared)                                                  AS reward_n,
       sum(reward_compared AND dr < 0)                                       AS reward_better,
       sum(reward_compared AND dr = 0)                                       AS reward_ties,
       sum(physical_compared)                                                AS physical_n,
       sum(physical_compared AND dp < 0 AND abs(dp) >= tie_band)             AS physical_better,
       sum(physical_compared AND (abs(dp) < tie_band OR dp = 0))             AS physical_ties,
       sum(NOT physical_compared)                                            AS physical_excluded
FROM pairs
GROUP BY objective, outcome
ORDER BY CASE outcome WHEN 'completion_time_s' THEN 1 WHEN 'pitch_rms_rad' THEN 2 WHEN 'roll_rms_rad' THEN 3 ELSE 4 END;
