-- The experiment's conditions in spec order.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT name
FROM condition
WHERE experiment_id = :experiment_id
ORDER BY condition_id;
