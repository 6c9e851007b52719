-- The experiment's conditions in spec order.
-- Parameter :experiment = experiment name.
SELECT k.name
FROM condition k
JOIN experiment x USING (experiment_id)
WHERE x.name = :experiment
ORDER BY x.experiment_id, k.condition_id;
