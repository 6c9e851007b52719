-- Every decision's commanded Θ in the completed episodes of one experiment
-- (docs/analysis.md, "Strategy authority"): the three paper components and
-- the gait components, NULL where the Strategy left them to the Execution.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT d.condition,
       d.context,
       d.v_x_mps,
       d.omega_z_radps,
       d.body_height_m,
       d.swing_height_m,
       d.gait_period_s,
       d.duty_factor
FROM v_decision d
JOIN episode e ON e.episode_id = d.episode_id
WHERE d.experiment_id = :experiment_id AND e.status = 'done'
ORDER BY d.condition, d.context, d.episode_id, d.step;
