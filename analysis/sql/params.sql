-- The parameters in force of one scope ('task', 'timing', 'metrics', ...),
-- each value as JSON text.
-- Parameters :experiment = experiment name, :scope = parameter scope.
SELECT p.name,
       p.value_json
FROM param p
JOIN experiment x USING (experiment_id)
WHERE x.name = :experiment AND p.scope = :scope
ORDER BY x.experiment_id;
