-- Per (context, condition), over every stored episode of the experiment:
-- the cells every count of the report compares (cells.csv).
--   n_episodes                  completed episodes (status 'done')
--   n_goal, n_fall, n_timeout   completed episodes by outcome
--   n_failed                    every other stored episode (a layer failed,
--                               the wall-clock budget ran out)
--   cbar_*                      reward side: mean over the completed episodes
--                               of each episode's rollout mean C̄_i =
--                               (1/N) Σ_t C_i,t (posture and traction are the
--                               two parts of C_S = max(C_posture, C_traction))
--   completion_time_s … energy_J  physical outcomes: mean over the episodes
--                               that reached the goal (NULL when none did), so
--                               a fall never passes for a short completion time
--   mean_*                      the mean Strategy action over the completed
--                               episodes' decisions (means of episode means)
-- With one repeat these are the episode's own values.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
WITH ep AS (
  SELECT e.episode_id, e.condition, e.context,
         e.status = 'done' AS done,
         e.status = 'done' AND e.outcome = 'goal' AS goal,
         e.outcome,
         e.completion_time_s, e.roll_rms_rad, e.pitch_rms_rad, e.attitude_rms_rad, e.slip_m, e.energy_J,
         avg(d.c_m) AS cbar_m, avg(d.c_s) AS cbar_s, avg(d.c_e) AS cbar_e,
         avg(d.c_posture) AS cbar_posture, avg(d.c_traction) AS cbar_traction,
         avg(d.v_x_mps) AS v_x, avg(d.omega_z_radps) AS omega_z, avg(d.body_height_m) AS h_body
  FROM v_episode e
  LEFT JOIN v_decision d USING (episode_id)
  WHERE e.experiment_id = :experiment_id
  GROUP BY e.episode_id
)
SELECT context,
       condition,
       sum(done)                                               AS n_episodes,
       sum(goal)                                               AS n_goal,
       sum(done AND outcome = 'fall')                          AS n_fall,
       sum(done AND outcome = 'timeout')                       AS n_timeout,
       count(*) - sum(done AND outcome IN ('goal', 'fall', 'timeout')) AS n_failed,
       avg(CASE WHEN done THEN cbar_m END)                     AS cbar_m,
       avg(CASE WHEN done THEN cbar_s END)                     AS cbar_s,
       avg(CASE WHEN done THEN cbar_e END)                     AS cbar_e,
       avg(CASE WHEN done THEN cbar_posture END)               AS cbar_posture,
       avg(CASE WHEN done THEN cbar_traction END)              AS cbar_traction,
       avg(CASE WHEN goal THEN completion_time_s END)          AS completion_time_s,
       avg(CASE WHEN goal THEN roll_rms_rad END)               AS roll_rms_rad,
       avg(CASE WHEN goal THEN pitch_rms_rad END)              AS pitch_rms_rad,
       avg(CASE WHEN goal THEN attitude_rms_rad END)           AS attitude_rms_rad,
       avg(CASE WHEN goal THEN slip_m END)                     AS slip_m,
       avg(CASE WHEN goal THEN energy_J END)                   AS energy_J,
       avg(CASE WHEN done THEN v_x END)                        AS mean_v_x_mps,
       avg(CASE WHEN done THEN omega_z END)                    AS mean_omega_z_radps,
       avg(CASE WHEN done THEN h_body END)                     AS mean_body_height_m
FROM ep
GROUP BY context, condition
ORDER BY context, condition;
