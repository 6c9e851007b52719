-- The experiment's contexts in spec order, with the effective JSON each was
-- run with (defaults merged): the report rebuilds terrains from it and
-- derives each context's terrain family and difficulty.
-- Parameter :experiment = experiment name.
SELECT c.name,
       c.spec_json
FROM context c
JOIN experiment x USING (experiment_id)
WHERE x.name = :experiment
ORDER BY c.context_id;
