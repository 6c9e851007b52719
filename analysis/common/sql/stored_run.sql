-- What loading a stored experiment's spec again needs: the spec as the run
-- was given it and where it found it, its hash and the --set overrides.
-- Parameter :experiment_id = experiment id.
SELECT experiment_id,
       name,
       spec_file,
       coalesce(spec_path, '') AS spec_path,
       spec_hash,
       overrides_json
FROM v_experiment
WHERE experiment_id = :experiment_id;
