-- Rollout means per episode (paper IV-B): C̄_i = (1/N) Σ_t C_i,t over the
-- N decisions of the episode, with the episode outcome J and the mean
-- Strategy action. Only completed episodes (status = 'done') count.
-- Parameter :experiment_id = experiment id (sqlite3: .param set :experiment_id 1).
SELECT e.episode_id,
       e.condition,
       e.context,
       e.context_seed,
       e.repeat_index,
       e.outcome,
       e.completion_time_s,
       e.roll_rms_rad,
       e.pitch_rms_rad,
       e.energy_J,
       avg(d.c_m)           AS cbar_m,
       avg(d.c_s)           AS cbar_s,
       avg(d.c_e)           AS cbar_e,
       avg(d.reward)        AS rbar,
       avg(d.v_x_mps)       AS mean_v_x_mps,
       avg(d.omega_z_radps) AS mean_omega_z_radps,
       avg(d.body_height_m) AS mean_body_height_m
FROM v_episode e
JOIN v_decision d USING (episode_id)
WHERE e.experiment_id = :experiment_id AND e.status = 'done'
GROUP BY e.episode_id
ORDER BY e.context, e.condition, e.repeat_index;
