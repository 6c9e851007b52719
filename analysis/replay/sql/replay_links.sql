-- The episodes `tracer report all` replays: for the experiment's first
-- context, each condition's first stored episode, in spec order.
-- Parameter :experiment_id = experiment id.
SELECT e.condition,
       e.context,
       e.outcome,
       min(e.episode_id) AS episode_id
FROM v_episode e
JOIN v_context c ON c.experiment_id = e.experiment_id AND c.name = e.context
JOIN v_condition k ON k.experiment_id = e.experiment_id AND k.name = e.condition
WHERE e.experiment_id = :experiment_id
  AND c.context_id = (SELECT min(context_id) FROM v_context WHERE experiment_id = :experiment_id)
GROUP BY e.condition
ORDER BY min(k.condition_id);
