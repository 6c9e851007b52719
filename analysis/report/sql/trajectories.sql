-- Base paths for the trajectory plots: per completed episode, the base
-- position (world frame, x forward at the start, z up) at the end of every
-- decision step. The path starts at the world origin, where the episode loop
-- resets the base.
-- Parameter :experiment_id = experiment id (sqlite3: .param set :experiment_id 1).
SELECT e.context,
       e.condition,
       e.episode_id,
       e.repeat_index,
       e.outcome,
       d.step,
       d.t_s,
       d.base_x_m,
       d.base_y_m
FROM v_episode e
JOIN v_decision d ON d.episode_id = e.episode_id
WHERE e.experiment_id = :experiment_id AND e.status = 'done'
ORDER BY e.context, e.condition, e.repeat_index, d.step;
