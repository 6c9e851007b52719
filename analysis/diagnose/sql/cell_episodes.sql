-- Every stored episode of an experiment by (condition, context), with its
-- status and why it failed: the evidence a diagnosis links to.
-- Parameter :experiment_id = experiment id.
SELECT episode_id,
       condition,
       context,
       repeat_index,
       status,
       outcome,
       failure_reason
FROM v_episode
WHERE experiment_id = :experiment_id
ORDER BY episode_id;
