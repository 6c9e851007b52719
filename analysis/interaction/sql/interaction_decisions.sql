-- The Interaction layer's signals per decision (docs/interaction.md): the
-- normalised prediction error, the realised and predicted response per
-- component, z and where the base was at the end of the
-- interval, for every condition whose Interaction layer predicts, with the
-- episode's perturbation seed (where a repeat moved its patches); the
-- conditions in spec order, so the first is the one the report compares
-- with every other.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT d.condition,
       d.context,
       d.episode_id,
       d.step,
       d.t_s,
       d.base_x_m,
       d.base_y_m,
       d.response_error,
       d.r_v_forward_mps, d.r_yaw_rate_radps, d.r_height_m, d.r_slip_mps, d.r_power_W, d.r_sinkage_m,
       d.rhat_v_forward_mps, d.rhat_yaw_rate_radps, d.rhat_height_m, d.rhat_slip_mps, d.rhat_power_W,
       d.rhat_sinkage_m,
       d.z_json,
       e.perturbation_seed
FROM v_decision d
JOIN v_episode e ON e.episode_id = d.episode_id
JOIN v_condition k ON k.experiment_id = d.experiment_id AND k.name = d.condition
WHERE d.experiment_id = :experiment_id AND d.response_error IS NOT NULL
ORDER BY k.condition_id, d.context, d.episode_id, d.step;
