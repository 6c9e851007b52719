-- Per (context, condition): the mean over repeats of each episode's rollout
-- means and outcomes. With one repeat these are the episode's own values.
-- Every Table I count compares rows of this table.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
WITH ep AS (
  SELECT e.episode_id, e.condition, e.context, e.completion_time_s, e.roll_rms_rad, e.pitch_rms_rad, e.energy_J,
         avg(d.c_m) AS cbar_m, avg(d.c_s) AS cbar_s, avg(d.c_e) AS cbar_e,
         avg(d.v_x_mps) AS v_x, avg(d.omega_z_radps) AS omega_z, avg(d.body_height_m) AS h_body
  FROM v_episode e JOIN v_decision d USING (episode_id)
  WHERE e.experiment_id = :experiment_id AND e.status = 'done'
  GROUP BY e.episode_id
)
SELECT context,
       condition,
       count(*)               AS n_episodes,
       avg(cbar_m)            AS cbar_m,
       avg(cbar_s)            AS cbar_s,
       avg(cbar_e)            AS cbar_e,
       avg(completion_time_s) AS completion_time_s,
       avg(roll_rms_rad)      AS roll_rms_rad,
       avg(pitch_rms_rad)     AS pitch_rms_rad,
       avg(energy_J)          AS energy_J,
       avg(v_x)               AS mean_v_x_mps,
       avg(omega_z)           AS mean_omega_z_radps,
       avg(h_body)            AS mean_body_height_m
FROM ep
GROUP BY context, condition
ORDER BY context, condition;
