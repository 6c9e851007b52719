-- Every decision's commanded Θ in the completed episodes of one experiment
-- (docs/analysis.md, "Strategy authority" and "Where a preference is
-- lost"): the three paper components and the gait components, NULL where
-- the Strategy left them to the Execution; beside them the conditioning β
-- the Objective chose, the forward velocity realised over the interval that
-- followed and the Interaction layer's normalised prediction error (NULL
-- without a predictor).
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT d.condition,
       d.context,
       d.beta_m, d.beta_s, d.beta_e,
       d.v_x_mps,
       d.omega_z_radps,
       d.body_height_m,
       d.swing_height_m,
       d.gait_period_s,
       d.duty_factor,
       d.r_v_forward_mps,
       d.response_error
FROM v_decision d
JOIN v_episode e ON e.episode_id = d.episode_id
WHERE d.experiment_id = :experiment_id AND e.status = 'done'
ORDER BY d.condition, d.context, d.episode_id, d.step;
