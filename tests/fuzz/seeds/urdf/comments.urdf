<?xml version="1.0"?>
<!-- <link name="x"> -->
<robot name="r"><![CDATA[<a><b>]]><link name="base" a="x>y"/></robot>
