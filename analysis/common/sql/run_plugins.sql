-- The plugin files an experiment loaded, with their contents' SHA-256.
-- Parameter :experiment_id = experiment id.
SELECT path, sha256
FROM v_plugin
WHERE experiment_id = :experiment_id
ORDER BY plugin_id;
