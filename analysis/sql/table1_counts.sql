-- Table I counts in plain SQL (the report computes the same numbers and a
-- test checks that they agree). For each objective i and its anchor
-- condition, over the contexts where both the anchor and 'balanced' have
-- completed episodes:
--   reward_better: C̄_i(anchor) < C̄_i(balanced); reward_ties: equal;
--   physical_better / physical_ties: the matching physical outcome, lower is
--   better; completion time ties when the difference is under one decision
--   step (0.2 s); other outcomes tie only when equal.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
WITH m AS (
  SELECT e.condition, e.context,
         avg(d_cm) AS cbar_m, avg(d_cs) AS cbar_s, avg(d_ce) AS cbar_e,
         avg(e.completion_time_s) AS t, avg(e.roll_rms_rad) AS roll, avg(e.pitch_rms_rad) AS pitch,
         avg(e.energy_J) AS energy
  FROM v_episode e
  JOIN (SELECT episode_id, avg(c_m) AS d_cm, avg(c_s) AS d_cs, avg(c_e) AS d_ce
        FROM v_decision GROUP BY episode_id) USING (episode_id)
  WHERE e.experiment_id = :experiment_id AND e.status = 'done'
  GROUP BY e.condition, e.context
),
pairs AS (
  SELECT 'motion' AS objective, 'completion_time_s' AS outcome, a.context,
         a.cbar_m - b.cbar_m AS dr, a.t - b.t AS dp, 0.2 AS tie_band
  FROM m a JOIN m b ON a.context = b.context AND a.condition = 'motion' AND b.condition = 'balanced'
  UNION ALL
  SELECT 'stability', 'pitch_rms_rad', a.context, a.cbar_s - b.cbar_s, a.pitch - b.pitch, 0.0
  FROM m a JOIN m b ON a.context = b.context AND a.condition = 'stability' AND b.condition = 'balanced'
  UNION ALL
  SELECT 'stability', 'roll_rms_rad', a.context, a.cbar_s - b.cbar_s, a.roll - b.roll, 0.0
  FROM m a JOIN m b ON a.context = b.context AND a.condition = 'stability' AND b.condition = 'balanced'
  UNION ALL
  SELECT 'energy', 'energy_J', a.context, a.cbar_e - b.cbar_e, a.energy - b.energy, 0.0
  FROM m a JOIN m b ON a.context = b.context AND a.condition = 'energy' AND b.condition = 'balanced'
)
SELECT objective,
       outcome,
       count(*)                                             AS n_contexts,
       sum(dr < 0)                                          AS reward_better,
       sum(dr = 0)                                          AS reward_ties,
       sum(dp < 0 AND abs(dp) >= tie_band)                  AS physical_better,
       sum(abs(dp) < tie_band OR dp = 0)                    AS physical_ties
FROM pairs
GROUP BY objective, outcome
ORDER BY CASE outcome WHEN 'completion_time_s' THEN 1 WHEN 'pitch_rms_rad' THEN 2 WHEN 'roll_rms_rad' THEN 3 ELSE 4 END;
