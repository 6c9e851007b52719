-- Every stored episode's goal outcome, by condition, context and repeat:
-- the goal rates and the paired (McNemar) goal comparisons. An episode that
-- failed (status 'failed' or 'timeout') did not reach the goal.
-- Parameter :experiment_id = experiment id (sqlite3: .param set :experiment_id 1).
SELECT condition,
       context,
       repeat_index,
       CASE WHEN status = 'done' AND outcome = 'goal' THEN 1 ELSE 0 END AS reached
FROM v_episode
WHERE experiment_id = :experiment_id
ORDER BY condition, context, repeat_index;
