-- The parameters in force of one scope ('task', 'timing', 'metrics', ...),
-- each value as JSON text.
-- Parameters :experiment_id = experiment id (experiments.sql lists them),
-- :scope = parameter scope.
SELECT name,
       value_json
FROM v_param
WHERE experiment_id = :experiment_id AND scope = :scope
ORDER BY name;
