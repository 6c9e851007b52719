-- Every stored decision of one episode, all its columns (the replay plots
-- Θ, the costs and the response error, and checks Θ and the base position
-- against the re-simulation).
-- Parameter :episode_id = v_episode.episode_id.
SELECT *
FROM v_decision
WHERE episode_id = :episode_id
ORDER BY step;
