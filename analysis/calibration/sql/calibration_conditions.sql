-- The calibration study's conditions in spec order: the Objective plugin
-- each uses, its physical preference η, and per context the mean β its
-- Objective chose over the stored decisions (NULL without a decision).
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT k.name,
       k.objective_plugin,
       k.eta_m, k.eta_s, k.eta_e,
       d.context,
       d.beta_m, d.beta_s, d.beta_e
FROM v_condition k
LEFT JOIN (SELECT condition, context, avg(beta_m) AS beta_m, avg(beta_s) AS beta_s, avg(beta_e) AS beta_e
           FROM v_decision WHERE experiment_id = :experiment_id GROUP BY condition, context) d
       ON d.condition = k.name
WHERE k.experiment_id = :experiment_id
ORDER BY k.condition_id, d.context;
