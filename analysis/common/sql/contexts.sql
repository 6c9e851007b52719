-- The experiment's contexts in spec order, with the effective JSON each was
-- run with (defaults merged): the report rebuilds terrains from it and
-- derives each context's terrain family and difficulty.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT name,
       spec_json
FROM v_context
WHERE experiment_id = :experiment_id
ORDER BY context_id;
