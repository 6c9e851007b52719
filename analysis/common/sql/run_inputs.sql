-- Every file an experiment read (robot, meshes, policy and model files),
-- by where the spec names it, with its contents' SHA-256.
-- Parameter :experiment_id = experiment id.
SELECT pointer, sha256
FROM v_input_file
WHERE experiment_id = :experiment_id;
